#include "engine/world/vehicle.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

TEST(DriveRoute, SamplesTheRouteAtTheSpacingWithSmoothTurns) {
  const auto route = SceneRoute(BuildCampusScene(1), "acquisition");
  DriveOptions options;
  options.spacing_m = 0.3;
  options.turn_radius_m = 2.0;
  const std::vector<VehiclePose> poses = DriveRoute(route, options);
  // The rounded corner shortens the path by r (2 - pi / 2) for a right angle.
  const double expected_length = PolylineLength(route) - 2.0 * (2.0 - kPi / 2);
  EXPECT_EQ(poses.size(), static_cast<std::size_t>(std::floor(expected_length / 0.3)) + 1);
  EXPECT_NEAR((poses.front().position - route.front()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(poses.front().world_from_cam.translation.z(), 1.2, 1e-12);
  double max_step = 0, max_turn = 0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    max_step = std::max(max_step, (poses[i].position - poses[i - 1].position).norm());
    max_turn =
        std::max(max_turn, std::abs(WrapAngle(poses[i].heading_rad - poses[i - 1].heading_rad)));
    EXPECT_LT(DistanceToPolyline(poses[i].position, route), 2.0 * (std::sqrt(2.0) - 1) + 1e-6);
    // The camera looks along the heading.
    EXPECT_NEAR(HeadingOfCamera(poses[i].world_from_cam), poses[i].heading_rad, 1e-9);
  }
  EXPECT_LE(max_step, 0.3 + 1e-9);
  EXPECT_NEAR(max_turn, 0.3 / 2.0, 1e-6);  // spacing / radius on the arc
  EXPECT_NEAR(poses.front().heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(poses.back().heading_rad, -kPi / 2, 1e-12);
}

TEST(DriveRoute, SharpCornersTurnInOneStep) {
  DriveOptions options;
  options.turn_radius_m = 0;
  options.spacing_m = 1.0;
  const auto poses = DriveRoute({{0, 0}, {10, 0}, {10, 10}}, options);
  ASSERT_EQ(poses.size(), 21u);
  EXPECT_NEAR(poses[10].position.x(), 10.0, 1e-9);
  EXPECT_NEAR(poses[9].heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(poses[11].heading_rad, kPi / 2, 1e-12);
}

TEST(DriveRoute, BadRoutesThrow) {
  EXPECT_THROW(DriveRoute({{1, 1}}, {}), InputError);
  EXPECT_THROW(DriveRoute({{1, 1}, {1, 1}}, {}), InputError);
  DriveOptions options;
  options.spacing_m = 0;
  EXPECT_THROW(DriveRoute({{0, 0}, {1, 0}}, options), OptionsError);
}

// Recovers the measured increments from the odometry samples and compares their statistics
// with the configured noise over a long run (no images are rendered).
TEST(Odometry, NoiseStatisticsMatchTheConfiguredValues) {
  std::vector<Eigen::Vector2d> route;
  for (int k = 0; k <= 100; ++k) route.push_back({(k % 2) * 5.0, 100.0 * k});  // zig-zag, 10 km
  DriveOptions drive;
  drive.spacing_m = 0.3;
  const auto truth = DriveRoute(route, drive);
  OdometryNoise noise;
  noise.distance_scale_error = 0.02;
  noise.distance_sigma_per_sqrt_m = 0.01;
  noise.yaw_sigma_rad_per_sqrt_m = 0.003;
  noise.yaw_bias_rad_per_m = 0.001;
  noise.seed = 42;
  const auto odometry = SimulateOdometry(truth, noise);
  ASSERT_EQ(odometry.size(), truth.size());
  double sum_d = 0, sum_d2 = 0, sum_y = 0, sum_y2 = 0, true_length = 0, measured_length = 0;
  const std::size_t n = truth.size() - 1;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double ds = truth[i].distance_m - truth[i - 1].distance_m;
    const double dyaw = WrapAngle(truth[i].heading_rad - truth[i - 1].heading_rad);
    const double ds_m =
        std::hypot(odometry[i].x - odometry[i - 1].x, odometry[i].y - odometry[i - 1].y);
    const double dyaw_m = WrapAngle(odometry[i].yaw - odometry[i - 1].yaw);
    // Normalised residuals: scale-free noise per sqrt(m) and bias per m.
    const double rd = (ds_m - ds * (1 + noise.distance_scale_error)) / std::sqrt(ds);
    const double ry = (dyaw_m - dyaw) / std::sqrt(ds);
    sum_d += rd;
    sum_d2 += rd * rd;
    sum_y += ry;
    sum_y2 += ry * ry;
    true_length += ds;
    measured_length += ds_m;
  }
  EXPECT_NEAR(measured_length / true_length - 1, noise.distance_scale_error, 4e-4);
  const double mean_d = sum_d / n, mean_y = sum_y / n;
  EXPECT_NEAR(std::sqrt(sum_d2 / n - mean_d * mean_d), noise.distance_sigma_per_sqrt_m,
              0.03 * noise.distance_sigma_per_sqrt_m);
  // The bias shows as a mean of bias * sqrt(ds) in the normalised yaw residual.
  EXPECT_NEAR(mean_y / std::sqrt(drive.spacing_m), noise.yaw_bias_rad_per_m,
              0.1 * noise.yaw_bias_rad_per_m);
  EXPECT_NEAR(std::sqrt(sum_y2 / n - mean_y * mean_y), noise.yaw_sigma_rad_per_sqrt_m,
              0.03 * noise.yaw_sigma_rad_per_sqrt_m);
  // Same seed, same odometry; the start is the true pose.
  EXPECT_EQ(SimulateOdometry(truth, noise).back().x, odometry.back().x);
  EXPECT_NEAR(odometry.front().x, truth.front().position.x(), 1e-12);
  noise.start_at_true_pose = false;
  EXPECT_EQ(SimulateOdometry(truth, noise).front().yaw, 0.0);
}

TEST(Odometry, WithoutNoiseItFollowsTheTruth) {
  const auto truth = DriveRoute(SceneRoute(BuildCampusScene(1), "acquisition"), {});
  OdometryNoise noise;
  noise.distance_scale_error = noise.distance_sigma_per_sqrt_m = 0;
  noise.yaw_sigma_rad_per_sqrt_m = noise.yaw_bias_rad_per_m = 0;
  const auto odometry = SimulateOdometry(truth, noise);
  EXPECT_NEAR(odometry.back().x, truth.back().position.x(), 0.05);
  EXPECT_NEAR(odometry.back().y, truth.back().position.y(), 0.05);
}

}  // namespace
}  // namespace viewseq
