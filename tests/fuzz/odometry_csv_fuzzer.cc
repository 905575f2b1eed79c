// Odometry CSV (docs/formats.md, Odometry CSV).
#include "engine/io/odometry_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return viewseq::fuzz::Guard([&] {
    viewseq::ParseOdometryCsv(std::string(viewseq::fuzz::Bytes(data, size)), "odometry.csv");
  });
}
