// Location models: locations.json and location_NN.model in a folder. The input is split at
// the first line "====": locations.json before, the text of location_00.model after (the
// other models are copies).
#include "engine/localization/location_models.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = viewseq::fuzz::Bytes(data, size);
  const std::size_t split = input.find("\n====\n");
  const std::string_view meta = input.substr(0, split);
  const std::string_view model =
      split == std::string_view::npos ? std::string_view() : input.substr(split + 6);
  viewseq::fuzz::WriteInput(meta, "locations/locations.json");
  for (const char* name : {"location_00.model", "location_01.model"}) {
    viewseq::fuzz::WriteInput(model, std::string("locations/") + name);
  }
  return viewseq::fuzz::Guard(
      [&] { viewseq::LocationModels::Load(viewseq::fuzz::Scratch() / "locations"); });
}
