#include "engine/mapping/pair_front_end.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"
#include "engine/mapping/relative_pose_refinement.h"

namespace viewseq {
namespace {

// A 768x512 pinhole pair looking at a facade: points on one plane (the case where the
// eight-point algorithm is degenerate) plus, optionally, a few off the plane; pixel noise and a
// fraction of random correspondences.
struct FacadePair {
  Camera camera = Camera::Pinhole(768, 512, 690.0, 690.0, 384.0, 256.0);
  ImageFeatures a, b;
  std::vector<FeatureMatch> matches;
  Rigid3d cam2_from_cam1;
};

FacadePair MakeFacadePair(int count, double noise_px, double outlier_fraction, std::uint64_t seed) {
  Rng rng = MakeRng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  FacadePair pair;
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(DegToRad(-6.0), Eigen::Vector3d(0.05, 1.0, 0.1).normalized())
          .toRotationMatrix();
  const Eigen::Vector3d center2_in_1(0.8, 0.05, 0.1);
  pair.cam2_from_cam1 = Rigid3d(r.transpose(), -r.transpose() * center2_in_1);
  auto observe = [&](const Eigen::Vector3d& point_in_cam, ImageFeatures& f) {
    const auto pixel = pair.camera.Project(point_in_cam);
    if (!pixel) return false;
    const Eigen::Vector2d noisy = *pixel + Eigen::Vector2d(noise(rng), noise(rng));
    f.bearings.push_back(pair.camera.Unproject(noisy).normalized());
    return true;
  };
  while (static_cast<int>(pair.a.bearings.size()) < count) {
    // The facade: z = 8 m in camera 1, slightly slanted.
    const double x = 4.0 * u(rng);
    const double y = 2.5 * u(rng);
    const Eigen::Vector3d p1(x, y, 8.0 + 0.3 * x);
    const Eigen::Vector3d p2 = pair.cam2_from_cam1 * p1;
    if (p2.z() < 0.5 || !pair.camera.Project(p2) || !pair.camera.Project(p1)) continue;
    observe(p1, pair.a);
    observe(p2, pair.b);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < pair.b.bearings.size(); ++i) {
    if (unit(rng) < outlier_fraction) {
      pair.b.bearings[i] =
          pair.camera.Unproject(Eigen::Vector2d(768 * unit(rng), 512 * unit(rng))).normalized();
    }
    pair.matches.push_back({static_cast<int>(i), static_cast<int>(i)});
  }
  return pair;
}

double RotationErrorDeg(const Rigid3d& a, const Rigid3d& b) {
  return RadToDeg(RotationAngleBetween(a.rotation, b.rotation));
}

double DirectionErrorDeg(const Rigid3d& a, const Rigid3d& b) {
  return BearingAngleDeg(a.translation, b.translation);
}

TEST(PairFrontEnd, SampsonRefinementConvergesToTheExactPose) {
  const FacadePair pair = MakeFacadePair(300, 0.0, 0.0, 3);
  std::vector<int> all(pair.matches.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  // Start 0.5 degrees and a few degrees of direction away from the truth.
  const Eigen::Matrix3d r_off =
      Eigen::AngleAxisd(DegToRad(0.5), Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t_true = pair.cam2_from_cam1.translation.normalized();
  const Rigid3d start(r_off * pair.cam2_from_cam1.RotationMatrix(),
                      (t_true + Eigen::Vector3d(0.02, -0.05, 0.03)).normalized());
  const Rigid3d refined =
      RefineRelativePoseSampson(pair.a.bearings, pair.b.bearings, all, DegToRad(0.03), 50, start);
  EXPECT_LT(RotationErrorDeg(refined, pair.cam2_from_cam1), 1e-5);
  EXPECT_LT(DirectionErrorDeg(refined, pair.cam2_from_cam1), 1e-4);
  EXPECT_NEAR(refined.translation.norm(), 1.0, 1e-12);
}

TEST(PairFrontEnd, PlanarFacadeWithNoiseAndOutliers) {
  const FacadePair pair = MakeFacadePair(800, 0.3, 0.25, 4);
  const auto result =
      EstimatePairPose(pair.a, pair.b, pair.matches, pair.camera, PairFrontEndOptions{});
  ASSERT_TRUE(result.has_value());
  const double rotation = RotationErrorDeg(result->cam2_from_cam1, pair.cam2_from_cam1);
  const double direction = DirectionErrorDeg(result->cam2_from_cam1, pair.cam2_from_cam1);
  std::printf("planar facade: rotation %.4f deg, direction %.3f deg, %zu inliers\n", rotation,
              direction, result->inliers.size());
  EXPECT_LT(rotation, 0.05);
  EXPECT_LT(direction, 0.2);
  EXPECT_GT(result->inliers.size(), 500u);
  EXPECT_NEAR(result->cam2_from_cam1.translation.norm(), 1.0, 1e-9);
}

TEST(PairFrontEnd, MutualMatchingKeepsOnlyMutualNearestNeighbours) {
  // Three descriptors in a, two in b: a0 and a1 both have b0 nearest, only a0 is b0's nearest.
  ImageFeatures a, b;
  a.descriptors = (cv::Mat_<float>(3, 2) << 0, 0, 0.3, 0, 10, 10);
  b.descriptors = (cv::Mat_<float>(2, 2) << 0.05, 0, 10, 10.2);
  const auto plain = MatchFeatures(a, b, 0.9, false);
  const auto mutual = MatchFeatures(a, b, 0.9, true);
  EXPECT_EQ(plain.size(), 3u);
  ASSERT_EQ(mutual.size(), 2u);
  EXPECT_EQ(mutual[0].index_a, 0);
  EXPECT_EQ(mutual[0].index_b, 0);
  EXPECT_EQ(mutual[1].index_a, 2);
  EXPECT_EQ(mutual[1].index_b, 1);
}

TEST(PairFrontEnd, RefusesBadOptions) {
  PairFrontEndOptions options;
  options.ratio_test = 1.5;
  EXPECT_THROW(options.Check(), OptionsError);
  options = PairFrontEndOptions{};
  options.ransac_threshold_px = 0;
  EXPECT_THROW(options.Check(), OptionsError);
}

}  // namespace
}  // namespace viewseq
