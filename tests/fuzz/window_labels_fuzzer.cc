// Window-label files (*.windows.json beside real images, docs/formats.md).
#include "engine/recognition/training_set.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path =
      viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "labels.windows.json");
  return viewseq::fuzz::Guard([&] { viewseq::WindowLabelFile::Read(path); });
}
