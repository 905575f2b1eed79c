#include "engine/mapping/map_io.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/ply_io.h"
#include "engine/io/trajectory_io.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

Map ExampleMap(const fs::path& root) {
  Map map;
  map.dataset_root = root;
  map.bucket_size_m = 1.75;
  map.provenance = {{"method", "test"}, {"frames", 3}};
  map.id = ProvenanceId(map.provenance);
  map.report = {{"points", 2}};
  for (int i = 0; i < 3; ++i) {
    Keyframe k;
    k.id = i * 2;
    k.timestamp = 0.1 * i + 1e-7;
    k.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(0.1 * i, 1.0 / 3.0, 1.2), 0.3 * i);
    k.image_path = root / "images" / ("00000" + std::to_string(i) + ".png");
    k.camera = Camera::Equirectangular(1024, 512);
    map.keyframes.push_back(k);
  }
  // One keyframe outside the dataset folder and with its own camera.
  map.keyframes[2].image_path = "/elsewhere/x.png";
  map.keyframes[2].camera = Camera::Pinhole(640, 480, 500.123456789, 501, 320.5, 240.25)
                                .WithDistortion(0.1, -0.01, 1e-4, 0);
  MapPoint a;
  a.point_in_world = Eigen::Vector3d(1.0 / 7.0, -2.5e-3, 3.14159265358979);
  a.r = 10;
  a.g = 20;
  a.b = 30;
  a.observations = 7;
  MapPoint b;
  b.point_in_world = Eigen::Vector3d(-40.25, 12, 0.333333333333);
  map.points = {a, b};
  return map;
}

TEST(MapIo, RoundTripsIdentically) {
  const fs::path dir = fs::temp_directory_path() / ("viewseq_map_io_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Map map = ExampleMap("/data/run1");
  SaveMap(map, dir / "map");
  for (const char* name : {"points.ply", "trajectory.tum", "map.json", "report.json"}) {
    EXPECT_TRUE(fs::exists(dir / "map" / name)) << name;
  }
  const Map loaded = LoadMap(dir / "map");
  EXPECT_EQ(loaded.id, map.id);
  EXPECT_EQ(loaded.bucket_size_m, map.bucket_size_m);
  EXPECT_EQ(loaded.dataset_root, map.dataset_root);
  EXPECT_EQ(loaded.provenance, map.provenance);
  EXPECT_EQ(loaded.report, map.report);
  ASSERT_EQ(loaded.keyframes.size(), map.keyframes.size());
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
    EXPECT_EQ(loaded.keyframes[i].id, map.keyframes[i].id);
    EXPECT_EQ(loaded.keyframes[i].timestamp, map.keyframes[i].timestamp);
    EXPECT_EQ(loaded.keyframes[i].image_path, map.keyframes[i].image_path);
    EXPECT_EQ(loaded.keyframes[i].camera, map.keyframes[i].camera);
    EXPECT_EQ(loaded.keyframes[i].world_from_cam.translation,
              map.keyframes[i].world_from_cam.translation);
    EXPECT_EQ(loaded.keyframes[i].world_from_cam.rotation.coeffs(),
              map.keyframes[i].world_from_cam.rotation.coeffs());
  }
  ASSERT_EQ(loaded.points.size(), map.points.size());
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    EXPECT_EQ(loaded.points[i].point_in_world, map.points[i].point_in_world);
    EXPECT_EQ(loaded.points[i].r, map.points[i].r);
    EXPECT_EQ(loaded.points[i].g, map.points[i].g);
    EXPECT_EQ(loaded.points[i].b, map.points[i].b);
    EXPECT_EQ(loaded.points[i].observations, map.points[i].observations);
  }
  // The files open with the generic readers too.
  EXPECT_EQ(ReadPly(dir / "map" / "points.ply").positions.size(), 2u);
  EXPECT_EQ(ReadTumTrajectory(dir / "map" / "trajectory.tum").size(), 3u);
  // Saving again replaces the folder as a whole.
  Map smaller = map;
  smaller.points.resize(1);
  SaveMap(smaller, dir / "map");
  EXPECT_EQ(LoadMap(dir / "map").points.size(), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace viewseq
