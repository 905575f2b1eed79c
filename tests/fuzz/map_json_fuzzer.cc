// map.json of a map folder (docs/formats.md, Map folder), with a valid points.ply and
// trajectory.tum beside it.
#include "engine/mapping/map_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool files = [] {
    viewseq::fuzz::WriteInput(
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n1 2 3\n4 5 6\n",
        "map/points.ply");
    viewseq::fuzz::WriteInput("0 0 0 1.2 0 0 0 1\n1 1 0 1.2 0 0 0 1\n", "map/trajectory.tum");
    return true;
  }();
  (void)files;
  viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "map/map.json");
  return viewseq::fuzz::Guard([&] { viewseq::LoadMap(viewseq::fuzz::Scratch() / "map"); });
}
