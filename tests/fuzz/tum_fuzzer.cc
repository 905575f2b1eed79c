// TUM trajectory text (docs/formats.md, TUM trajectory).
#include "engine/io/trajectory_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return viewseq::fuzz::Guard([&] {
    viewseq::ParseTumTrajectory(std::string(viewseq::fuzz::Bytes(data, size)), "fuzz.tum");
  });
}
