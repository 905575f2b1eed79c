// `viewseq map export` as a user runs it: a COLMAP model of a pinhole map, PLY, and the
// refusals (a panoramic map, an unknown format, a folder of user files).
#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "engine/io/colmap_io.h"
#include "engine/io/dataset_io.h"
#include "tests/cli/cli_fixture.h"

namespace viewseq::cli_test {
namespace {

using CliMapExport = CliFixture;

TEST_F(CliMapExport, WritesACOLMAPModelOfAPinholeMapAndRefusesAPanoramicOne) {
  ExpectRefused({"map", "export", map_dir().string(), "--format", "colmap-text", "--out",
                 (root_ / "colmap").string()},
                map_dir(), "COLMAP has no equirectangular camera model");
  EXPECT_FALSE(fs::exists(root_ / "colmap"));
  ExpectExit(2,
             {"map", "export", map_dir().string(), "--format", "nvm", "--out",
              (root_ / "colmap").string()},
             map_dir(), "--format: 'nvm' is not");
  // PLY and TUM of the same map.
  const RunResult ply = Run({"map", "export", map_dir().string(), "--format", "ply", "--out",
                             (root_ / "points.ply").string()});
  EXPECT_EQ(ply.exit_code, 0) << ply.err;
  EXPECT_NE(ply.out.find("10 points"), std::string::npos) << ply.out;

  // A pinhole map: a tiny one written here, exported as text.
  Map map;
  map.dataset_root = dataset();
  for (int i = 0; i < 2; ++i) {
    Keyframe k;
    k.id = i;
    k.world_from_cam.translation = Eigen::Vector3d(0.5 * i, 0, 0);
    k.image_path = dataset() / "images" / DatasetImageName(i);
    k.camera = Camera::Pinhole(32, 16, 20, 20, 15.5, 7.5);
    map.keyframes.push_back(k);
  }
  for (int i = 0; i < 5; ++i) {
    MapPoint p;
    p.point_in_world = Eigen::Vector3d(0.1 * i, 0.05 * i, 5);
    p.observations = 2;
    map.points.push_back(p);
  }
  SaveMap(map, root_ / "pinhole_map");
  const RunResult r = Run({"map", "export", (root_ / "pinhole_map").string(), "--format",
                           "colmap-text", "--out", (root_ / "colmap").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ColmapModel model = ReadColmapModel(root_ / "colmap");
  EXPECT_EQ(model.cameras.size(), 1u);
  EXPECT_EQ(model.images.size(), 2u);
  EXPECT_EQ(model.points.size(), 5u);
  // A folder of user files is not replaced without --force.
  WriteFileAtomically(root_ / "notes" / "a.txt", std::string("mine"));
  ExpectRefused({"map", "export", (root_ / "pinhole_map").string(), "--format", "colmap-text",
                 "--out", (root_ / "notes").string()},
                root_ / "notes", "is not a COLMAP model folder");
}

}  // namespace
}  // namespace viewseq::cli_test
