// When a feature track becomes a map point: the accept/reject rule of the visual odometry.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/mapping/triangulation.h"

namespace viewseq {
namespace {

// A camera driving along +x at 1.2 m, looking along +y, every 0.3 m; `point` seen from
// `frames` of them with its bearings perturbed by `noise_deg` (alternating sides).
struct DrivenTrack {
  std::vector<Rigid3d> world_from_cam;
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<TrackObservation> observations;
};

DrivenTrack Drive(const Eigen::Vector3d& point, int frames, double noise_deg = 0) {
  DrivenTrack run;
  for (int f = 0; f < frames; ++f) {
    run.world_from_cam.push_back(
        WorldFromCamFromHeading(Eigen::Vector3d(0.3 * f, 0, 1.2), kPi / 2));
    run.rotation.push_back(run.world_from_cam.back().RotationMatrix());
    Eigen::Vector3d bearing = (run.world_from_cam.back().Inverse() * point).normalized();
    const double angle = DegToRad(noise_deg) * (f % 2 == 0 ? 1 : -1);
    bearing = (Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) * bearing).normalized();
    run.observations.push_back({f, bearing});
  }
  return run;
}

TEST(TriangulateTrack, RecoversAPointSeenAlongATrack) {
  const Eigen::Vector3d point(1.0, 6.0, 2.0);
  const DrivenTrack run = Drive(point, 8);
  const auto p = TriangulateTrack(run.observations, run.world_from_cam, run.rotation, {});
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - point).norm(), 1e-9);
}

TEST(TriangulateTrack, RejectsShortTracksSmallParallaxFarPointsAndInconsistentRays) {
  TrackTriangulationOptions options;
  const Eigen::Vector3d near_point(1.0, 6.0, 2.0);
  const DrivenTrack short_run = Drive(near_point, options.min_track_length - 1);
  EXPECT_FALSE(TriangulateTrack(short_run.observations, short_run.world_from_cam,
                                short_run.rotation, options));
  // 8 frames span 2.1 m: a point 200 m away subtends 0.6 degrees, below the 2-degree minimum.
  const DrivenTrack far_run = Drive(Eigen::Vector3d(1.0, 200.0, 2.0), 8);
  EXPECT_FALSE(
      TriangulateTrack(far_run.observations, far_run.world_from_cam, far_run.rotation, options));
  // Enough parallax but beyond the distance limit.
  TrackTriangulationOptions close_only = options;
  close_only.max_point_distance_m = 5;
  const DrivenTrack run = Drive(near_point, 8);
  EXPECT_FALSE(TriangulateTrack(run.observations, run.world_from_cam, run.rotation, close_only));
  // Rays that disagree by 0.5 degrees (the limit is 0.3) are refused; by 0.05 they are not.
  const DrivenTrack noisy = Drive(near_point, 8, 0.5);
  EXPECT_FALSE(TriangulateTrack(noisy.observations, noisy.world_from_cam, noisy.rotation, options));
  const DrivenTrack slightly = Drive(near_point, 8, 0.05);
  const auto p =
      TriangulateTrack(slightly.observations, slightly.world_from_cam, slightly.rotation, options);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - near_point).norm(), 0.1);
}

}  // namespace
}  // namespace viewseq
