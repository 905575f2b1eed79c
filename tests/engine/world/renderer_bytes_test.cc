// The renderer's images byte for byte: speed work on the ray caster must not move a single
// pixel (the experiment's Table I and every map and view are made from these images). The
// hashes were recorded with the renderer of commit 97bd974, before the ray caster was made
// faster; a change of the look is a deliberate change of these constants.
#include <cstdint>

#include <gtest/gtest.h>

#include "engine/core/rng.h"
#include "engine/world/renderer.h"
#include "engine/world/vehicle.h"
#include "tests/engine/world/campus_renderer_fixture.h"

namespace viewseq {
namespace {

using test::CampusRenderer;
using test::HashImage;

struct Hashes {
  std::uint64_t color = 0, labels = 0, depth = 0;
};

Hashes HashesOf(const RenderResult& r) {
  return {HashImage(r.color), HashImage(r.labels), HashImage(r.depth)};
}

void ExpectHashes(const RenderResult& r, const Hashes& expected, const char* what) {
  const Hashes got = HashesOf(r);
  EXPECT_EQ(got.color, expected.color) << what << ": colour";
  EXPECT_EQ(got.labels, expected.labels) << what << ": labels";
  EXPECT_EQ(got.depth, expected.depth) << what << ": depth";
}

// Acquisition frames as the simulator renders them (equirectangular, shadows, sensor noise),
// at the start, along the north wall, at the corner and along the east wall.
TEST(RendererBytes, AcquisitionFramesAreTheRecordedOnes) {
  DriveOptions drive;
  drive.spacing_m = 0.3;
  const std::vector<VehiclePose> poses =
      DriveRoute(SceneRoute(CampusRenderer().scene(), "acquisition"), drive);
  const Camera camera = Camera::Equirectangular(512, 256);
  const Condition condition = ConditionPreset("acquisition");
  const std::size_t frames[] = {0, 150, 268, 400};
  const Hashes expected[] = {
      {10696447989680683469u, 16775840088105610952u, 7703440788913093135u},
      {3338016823044175028u, 12095617780729939898u, 8917513909862763420u},
      {3404731798762320459u, 9996825187150517025u, 7246572669906247021u},
      {16789469444065066946u, 4841241573335145020u, 12256031013457038444u},
  };
  for (int i = 0; i < 4; ++i) {
    ASSERT_LT(frames[i], poses.size());
    RenderOptions options;
    options.noise_seed = HashMix(1, frames[i]);
    const RenderResult r =
        CampusRenderer().Render(camera, poses[frames[i]].world_from_cam, condition, options);
    ExpectHashes(r, expected[i], ("frame " + std::to_string(frames[i])).c_str());
  }
}

// Pinhole views of the test route under the other conditions: overcast (no shadow rays),
// low sun (long shadows), and 2x2 supersampling.
TEST(RendererBytes, PinholeViewsAreTheRecordedOnes) {
  const Camera camera = Camera::PinholeFromHfov(160, 120, 80);
  const Rigid3d east = WorldFromCamFromHeading(Eigen::Vector3d(-40, 25, 1.2), 0.0);
  const Rigid3d south = WorldFromCamFromHeading(Eigen::Vector3d(-10, 10, 1.2), -kPi / 2);
  RenderOptions plain;
  plain.noise_seed = 7;
  RenderOptions supersampled = plain;
  supersampled.supersample = 2;
  ExpectHashes(CampusRenderer().Render(camera, east, ConditionPreset("test-a"), plain),
               {7415549532915113251u, 2998934771069201925u, 2890365578221600694u}, "test-a east");
  ExpectHashes(CampusRenderer().Render(camera, south, ConditionPreset("test-b"), plain),
               {4572711403181329152u, 10833229175707505294u, 9171052178304162007u}, "test-b south");
  ExpectHashes(CampusRenderer().Render(camera, south, ConditionPreset("acquisition"), supersampled),
               {15624506983895265391u, 16722947883844104291u, 18132643200855239201u},
               "acquisition south, supersampled");
}

}  // namespace
}  // namespace viewseq
