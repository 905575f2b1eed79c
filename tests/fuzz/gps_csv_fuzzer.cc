// GPS CSV of `viewseq import --gps` (docs/formats.md, Imported sequences), then the fixes as
// local planar poses and one interpolation between them.
#include "engine/io/sequence_import.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return viewseq::fuzz::Guard([&] {
    const auto fixes =
        viewseq::ParseGpsCsv(std::string(viewseq::fuzz::Bytes(data, size)), "gps.csv");
    const auto poses = viewseq::GpsToLocalPoses(fixes);
    if (!poses.empty()) {
      viewseq::InterpolateOdometry(poses, 0.5 * (poses.front().timestamp + poses.back().timestamp));
    }
  });
}
