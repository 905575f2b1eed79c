// Strecha camera files (docs/formats.md, Strecha scene).
#include "engine/io/strecha_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return viewseq::fuzz::Guard([&] {
    viewseq::ParseStrechaCamera(std::string(viewseq::fuzz::Bytes(data, size)), "0000.jpg.camera");
  });
}
