// Object models: objects.svm and objects.svm.json. The input is split at the first line
// "====": the model text before, the metadata JSON after.
#include "engine/recognition/object_recognizer.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input = viewseq::fuzz::Bytes(data, size);
  const std::size_t split = input.find("\n====\n");
  const std::string_view model = input.substr(0, split);
  const std::string_view meta =
      split == std::string_view::npos ? std::string_view() : input.substr(split + 6);
  const auto path = viewseq::fuzz::WriteInput(model, "objects.svm");
  viewseq::fuzz::WriteInput(meta, "objects.svm.json");
  return viewseq::fuzz::Guard([&] { viewseq::ObjectRecognizer::Load(path); });
}
