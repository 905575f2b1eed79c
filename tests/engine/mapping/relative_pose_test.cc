#include "engine/mapping/relative_pose.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"

namespace viewseq {
namespace {

// Points around two cameras (omnidirectional: all directions), observed with angular noise;
// a fraction of the correspondences replaced by random directions.
struct Scenario {
  std::vector<Eigen::Vector3d> b1, b2;
  Rigid3d cam2_from_cam1;
};

Eigen::Vector3d Perturb(const Eigen::Vector3d& b, double sigma_rad, Rng& rng) {
  std::normal_distribution<double> n(0.0, sigma_rad);
  Eigen::Vector3d axis = b.unitOrthogonal();
  Eigen::Vector3d other = b.cross(axis);
  return (b + n(rng) * axis + n(rng) * other).normalized();
}

Scenario MakeScenario(int count, double noise_deg, double outlier_fraction, bool omni,
                      std::uint64_t seed) {
  Rng rng = MakeRng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario s;
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(DegToRad(7.0), Eigen::Vector3d(0.1, -1.0, 0.05).normalized()))
          .toRotationMatrix();
  const Eigen::Vector3d center2_in_1(0.25, 0.02, 0.3);  // camera 2's centre in camera 1
  s.cam2_from_cam1 = Rigid3d(r.transpose(), -r.transpose() * center2_in_1);
  const double sigma = DegToRad(noise_deg);
  while (static_cast<int>(s.b1.size()) < count) {
    Eigen::Vector3d dir(u(rng), u(rng), u(rng));
    if (dir.norm() < 0.1) continue;
    if (!omni) dir.z() = std::abs(dir.z()) + 1.0;
    const Eigen::Vector3d p1 = dir.normalized() * (3.0 + 20.0 * (0.5 + 0.5 * u(rng)));
    const Eigen::Vector3d p2 = s.cam2_from_cam1 * p1;
    if (!omni && p2.z() <= 0.1) continue;
    s.b1.push_back(Perturb(p1.normalized(), sigma, rng));
    s.b2.push_back(Perturb(p2.normalized(), sigma, rng));
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < s.b2.size(); ++i) {
    if (unit(rng) < outlier_fraction) {
      Eigen::Vector3d random(u(rng), u(rng), omni ? u(rng) : 1.0 + unit(rng));
      s.b2[i] = random.normalized();
    }
  }
  return s;
}

double TranslationDirectionErrorDeg(const Rigid3d& a, const Rigid3d& b) {
  // Compare camera 2's centre direction in camera 1.
  const Eigen::Vector3d ca = -(a.RotationMatrix().transpose() * a.translation);
  const Eigen::Vector3d cb = -(b.RotationMatrix().transpose() * b.translation);
  return BearingAngleDeg(ca, cb);
}

TEST(RelativePose, ExactBearingsRecoverThePose) {
  Scenario s = MakeScenario(200, 0.0, 0.0, true, 1);
  RelativePoseOptions options;
  auto result = EstimateRelativePose(s.b1, s.b2, options);
  ASSERT_TRUE(result.has_value());
  EXPECT_LT(
      RadToDeg(RotationAngleBetween(result->cam2_from_cam1.rotation, s.cam2_from_cam1.rotation)),
      1e-6);
  EXPECT_LT(TranslationDirectionErrorDeg(result->cam2_from_cam1, s.cam2_from_cam1), 1e-5);
  EXPECT_NEAR(result->cam2_from_cam1.translation.norm(), 1.0, 1e-9);
  EXPECT_EQ(result->inliers.size(), 200u);
}

TEST(RelativePose, NoiseAndThirtyPercentOutliersOmnidirectional) {
  Scenario s = MakeScenario(600, 0.03, 0.3, true, 2);
  RelativePoseOptions options;
  auto result = EstimateRelativePose(s.b1, s.b2, options);
  ASSERT_TRUE(result.has_value());
  EXPECT_LT(
      RadToDeg(RotationAngleBetween(result->cam2_from_cam1.rotation, s.cam2_from_cam1.rotation)),
      0.02);
  EXPECT_LT(TranslationDirectionErrorDeg(result->cam2_from_cam1, s.cam2_from_cam1), 0.5);
  // About 70 % of 600 are inliers; a few outliers happen to fall within the threshold.
  EXPECT_GT(result->inliers.size(), 380u);
  EXPECT_LT(result->inliers.size(), 450u);
  EXPECT_LT(result->median_error_deg, 0.08);
}

TEST(RelativePose, NoiseAndOutliersPinholeFieldOfView) {
  Scenario s = MakeScenario(400, 0.05, 0.2, false, 3);
  RelativePoseOptions options;
  options.ransac_threshold_deg = 0.25;
  auto result = EstimateRelativePose(s.b1, s.b2, options);
  ASSERT_TRUE(result.has_value());
  EXPECT_LT(
      RadToDeg(RotationAngleBetween(result->cam2_from_cam1.rotation, s.cam2_from_cam1.rotation)),
      0.1);
  EXPECT_LT(TranslationDirectionErrorDeg(result->cam2_from_cam1, s.cam2_from_cam1), 2.0);
}

TEST(RelativePose, DeterministicForASeed) {
  Scenario s = MakeScenario(300, 0.05, 0.3, true, 4);
  RelativePoseOptions options;
  auto a = EstimateRelativePose(s.b1, s.b2, options);
  auto b = EstimateRelativePose(s.b1, s.b2, options);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->inliers, b->inliers);
  EXPECT_EQ(a->cam2_from_cam1.translation, b->cam2_from_cam1.translation);
}

TEST(RelativePose, TooFewCorrespondencesGiveNoPose) {
  Scenario s = MakeScenario(20, 0.0, 0.0, true, 5);
  EXPECT_FALSE(EstimateRelativePose(s.b1, s.b2, RelativePoseOptions{}).has_value());
  // All outliers: no consistent model with enough support.
  Scenario random = MakeScenario(300, 0.0, 1.0, true, 6);
  EXPECT_FALSE(EstimateRelativePose(random.b1, random.b2, RelativePoseOptions{}).has_value());
}

TEST(RelativePose, MismatchedListsAndBadOptionsThrow) {
  std::vector<Eigen::Vector3d> a(40, Eigen::Vector3d::UnitZ()), b(39, Eigen::Vector3d::UnitZ());
  EXPECT_THROW(EstimateRelativePose(a, b, RelativePoseOptions{}), InputError);
  RelativePoseOptions bad;
  bad.ransac_threshold_deg = 0;
  EXPECT_THROW(EstimateRelativePose(a, a, bad), OptionsError);
}

TEST(RelativePose, TranslationGivenRotation) {
  Scenario s = MakeScenario(300, 0.03, 0.0, true, 7);
  auto t = EstimateTranslationGivenRotation(s.b1, s.b2, s.cam2_from_cam1.RotationMatrix());
  ASSERT_TRUE(t.has_value());
  EXPECT_LT(TranslationDirectionErrorDeg(*t, s.cam2_from_cam1), 0.5);
}

TEST(RelativePose, PureRotationHasNoTranslation) {
  Rng rng = MakeRng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3d> b1, b2;
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    b1.push_back(d);
    b2.push_back(r * d);
  }
  EXPECT_FALSE(EstimateTranslationGivenRotation(b1, b2, r).has_value());
  auto result = EstimateRelativePose(b1, b2, RelativePoseOptions{});
  if (result) {
    EXPECT_LT(result->median_parallax_deg, 0.01);
  }
}

// The Sampson refinement against OpenGV's (a point triangulated at every evaluation), inside
// the whole estimate, over noisy omnidirectional scenes with outliers: as accurate.
TEST(RelativePose, SampsonRefinementAsAccurateAsRefiningThroughTriangulation) {
  double rotation_error[2] = {0, 0}, translation_error[2] = {0, 0};
  constexpr int kScenes = 12;
  for (int scene = 0; scene < kScenes; ++scene) {
    const Scenario s = MakeScenario(500, 0.04, 0.25, true, 100 + scene);
    for (int triangulation = 0; triangulation < 2; ++triangulation) {
      RelativePoseOptions options;
      options.refine_through_triangulation = triangulation == 1;
      const auto result = EstimateRelativePose(s.b1, s.b2, options);
      ASSERT_TRUE(result.has_value());
      rotation_error[triangulation] += RadToDeg(
          RotationAngleBetween(result->cam2_from_cam1.rotation, s.cam2_from_cam1.rotation));
      translation_error[triangulation] +=
          TranslationDirectionErrorDeg(result->cam2_from_cam1, s.cam2_from_cam1);
    }
  }
  EXPECT_LT(rotation_error[0], 1.15 * rotation_error[1] + 1e-4);
  EXPECT_LT(translation_error[0], 1.15 * translation_error[1] + 1e-3);
  // Refinement must help at all: both means well below the unrefined solver's noise level.
  EXPECT_LT(rotation_error[0] / kScenes, 0.02);
  EXPECT_LT(translation_error[0] / kScenes, 0.5);
}

}  // namespace
}  // namespace viewseq
