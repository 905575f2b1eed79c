#include "engine/pipeline/study_views.h"

#include <gtest/gtest.h>

namespace viewseq {
namespace {

// Three panoramas of a world at 5 m in every direction; the map has keyframes for frames 0
// and 1 only, at poses away from the truth.
struct DenseScene {
  DepthPanoramas panoramas;
  std::vector<Rigid3d> truth;
  std::vector<Keyframe> keyframes;
};

DenseScene MakeDenseScene() {
  DenseScene s;
  s.panoramas.camera = Camera::Equirectangular(16, 8);
  for (int f = 0; f < 3; ++f) {
    const Rigid3d pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(f, 0, 1.2));
    s.truth.push_back(pose);
    s.panoramas.frame.push_back(f);
    s.panoramas.world_from_cam.push_back(pose);
    s.panoramas.cam_from_world.push_back(pose.Inverse());
    s.panoramas.depth.push_back(cv::Mat(8, 16, CV_32FC1, cv::Scalar(5.0f)));
  }
  for (int f = 0; f < 2; ++f) {
    Keyframe k;
    k.id = f;
    k.world_from_cam = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())),
                               Eigen::Vector3d(f + 0.5, 0.3, 1.2));
    s.keyframes.push_back(k);
  }
  return s;
}

// The perfect-geometry map moves the keyframes to the truth and lifts every panorama there;
// the map-pose variant keeps the map's keyframes, lifts each panorama at its frame's keyframe
// and skips the panorama without one.
TEST(StudyViews, DenseMapLiftsDepthAtTheChosenPoses) {
  const DenseScene s = MakeDenseScene();
  const Map truth_map =
      DenseDepthMap(s.keyframes, s.truth, s.panoramas, DenseMapPoses::kTrue, 1, 1, 150);
  const Map map_poses =
      DenseDepthMap(s.keyframes, s.truth, s.panoramas, DenseMapPoses::kMap, 1, 1, 150);
  ASSERT_EQ(truth_map.keyframes.size(), 2u);
  EXPECT_LT((truth_map.keyframes[1].world_from_cam.translation - s.truth[1].translation).norm(),
            1e-12);
  EXPECT_LT((map_poses.keyframes[1].world_from_cam.translation -
             s.keyframes[1].world_from_cam.translation)
                .norm(),
            1e-12);
  const std::size_t per_panorama = 16 * 8;
  ASSERT_EQ(truth_map.points.size(), 3 * per_panorama);
  ASSERT_EQ(map_poses.points.size(), 2 * per_panorama);
  for (std::size_t i = 0; i < map_poses.points.size(); ++i) {
    const Eigen::Vector3d& centre = s.keyframes[i / per_panorama].world_from_cam.translation;
    EXPECT_NEAR((map_poses.points[i].point_in_world - centre).norm(), 5.0, 1e-9);
    const Eigen::Vector3d& true_centre = s.truth[i / per_panorama].translation;
    EXPECT_NEAR((truth_map.points[i].point_in_world - true_centre).norm(), 5.0, 1e-9);
  }
  // Depth beyond the limit is left out.
  EXPECT_TRUE(DenseDepthMap(s.keyframes, s.truth, s.panoramas, DenseMapPoses::kTrue, 1, 1, 4)
                  .points.empty());
}

TEST(StudyViews, ThinnedMapDrawsTheCountReproducibly) {
  Map map;
  for (int i = 0; i < 1000; ++i) {
    MapPoint p;
    p.point_in_world = Eigen::Vector3d(i, 0, 0);
    map.points.push_back(p);
  }
  const Map a = ThinnedMap(map, 100, 7);
  const Map b = ThinnedMap(map, 100, 7);
  const Map c = ThinnedMap(map, 100, 8);
  ASSERT_EQ(a.points.size(), 100u);
  int same_as_other_seed = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].point_in_world, b.points[i].point_in_world);
    if (i > 0) {
      EXPECT_LT(a.points[i - 1].point_in_world.x(), a.points[i].point_in_world.x());
    }
    same_as_other_seed += a.points[i].point_in_world == c.points[i].point_in_world;
  }
  EXPECT_LT(same_as_other_seed, 50);
  // The draw spreads over the whole map, not its first points.
  EXPECT_GT(a.points.back().point_in_world.x(), 800);
  EXPECT_EQ(ThinnedMap(map, 5000, 7).points.size(), 1000u);
}

}  // namespace
}  // namespace viewseq
