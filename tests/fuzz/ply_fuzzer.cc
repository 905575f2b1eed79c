// PLY point clouds, ASCII and binary (docs/formats.md, Map folder).
#include "engine/io/ply_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "points.ply");
  return viewseq::fuzz::Guard([&] { viewseq::ReadPly(path); });
}
