// COLMAP text model (cameras.txt, images.txt, points3D.txt; docs/formats.md, COLMAP model):
// the input is the three files joined by lines "%%", then each camera as this program's.
#include "engine/io/colmap_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = viewseq::fuzz::Split(viewseq::fuzz::Bytes(data, size), "\n%%\n", 3);
  return viewseq::fuzz::Guard([&] {
    const viewseq::ColmapModel model =
        viewseq::ParseColmapText(parts[0], parts[1], parts[2], viewseq::fuzz::Scratch() / "colmap");
    for (const auto& camera : model.cameras) {
      viewseq::ColmapCameraToCamera(camera, "cameras.txt");
    }
  });
}
