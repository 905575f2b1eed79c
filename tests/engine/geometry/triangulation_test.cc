#include "engine/geometry/triangulation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

// Rotates `direction` by a random angle with standard deviation `sigma_rad` about a random axis
// perpendicular to it.
Eigen::Vector3d Perturb(const Eigen::Vector3d& direction, double sigma_rad, Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  axis = (axis - axis.dot(direction.normalized()) * direction.normalized()).normalized();
  return Eigen::AngleAxisd(sigma_rad * normal(rng), axis) * direction;
}

TEST(Triangulation, ExactRaysGiveTheExactPoint) {
  Rng rng = MakeRng(DefaultSeed(), 21);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d c1(uniform(rng), uniform(rng), uniform(rng));
    const Eigen::Vector3d c2 = c1 + Eigen::Vector3d(1 + uniform(rng), uniform(rng), 0.2);
    const Eigen::Vector3d point(10 * uniform(rng), 10 * uniform(rng), 15 + 10 * uniform(rng));
    const Ray r1{c1, point - c1}, r2{c2, point - c2};
    for (const auto& result : {TriangulateMidpoint(r1, r2), TriangulateLinear(r1, r2)}) {
      ASSERT_TRUE(result.has_value());
      EXPECT_LT((result->point - point).norm(), 1e-8 * point.norm());
      EXPECT_NEAR(result->parallax_deg, ParallaxAngleDeg(point, c1, c2), 1e-9);
      EXPECT_NEAR(result->depth1, (point - c1).norm(), 1e-6);
      EXPECT_NEAR(result->depth2, (point - c2).norm(), 1e-6);
    }
  }
}

// With 0.05 degree of bearing noise on each ray, 1 m baseline and 10 m depth, the depth error
// has a standard deviation of about depth^2 / baseline * noise * sqrt(2) = 100 * 8.7e-4 * 1.41
// = 0.12 m (the median of its magnitude 0.08 m). Bounds: median below 1.2 sigma, 95th
// percentile below 4 sigma.
TEST(Triangulation, NoisyRaysStayWithinTheExpectedError) {
  Rng rng = MakeRng(DefaultSeed(), 22);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const double sigma = DegToRad(0.05);
  std::vector<double> midpoint_errors, linear_errors;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d c1 = Eigen::Vector3d::Zero(), c2(1, 0, 0);
    const Eigen::Vector3d point(0.5 + 3 * uniform(rng), 2 * uniform(rng), 10);
    const Ray r1{c1, Perturb(point - c1, sigma, rng)}, r2{c2, Perturb(point - c2, sigma, rng)};
    const auto midpoint = TriangulateMidpoint(r1, r2);
    const auto linear = TriangulateLinear(r1, r2);
    ASSERT_TRUE(midpoint && linear);
    midpoint_errors.push_back((midpoint->point - point).norm());
    linear_errors.push_back((linear->point - point).norm());
    // The two methods agree to well below the noise.
    EXPECT_LT((midpoint->point - linear->point).norm(), 0.05);
  }
  for (auto* errors : {&midpoint_errors, &linear_errors}) {
    std::sort(errors->begin(), errors->end());
    const double median = (*errors)[errors->size() / 2];
    const double p95 = (*errors)[errors->size() * 95 / 100];
    EXPECT_LT(median, 0.15);
    EXPECT_GT(median, 0.01);  // the noise is really there
    EXPECT_LT(p95, 0.5);
  }
}

TEST(Triangulation, ParallelRaysAndPointsBehindAreRefused) {
  const Ray r1{{0, 0, 0}, {0, 0, 1}};
  const Ray parallel{{1, 0, 0}, {0, 0, 1}};
  EXPECT_FALSE(TriangulateMidpoint(r1, parallel).has_value());
  EXPECT_FALSE(TriangulateLinear(r1, parallel).has_value());
  // 0.05 degree apart: below the default 0.1 degree minimum parallax.
  const Ray nearly{{1, 0, 0}, {-std::tan(DegToRad(0.05)), 0, 1}};
  EXPECT_FALSE(TriangulateMidpoint(r1, nearly).has_value());
  TriangulationOptions loose;
  loose.min_parallax_deg = 0.01;
  ASSERT_TRUE(TriangulateMidpoint(r1, nearly, loose).has_value());
  EXPECT_NEAR(TriangulateMidpoint(r1, nearly, loose)->point.z(), 1 / std::tan(DegToRad(0.05)),
              1e-6);
  // Rays that meet behind the cameras.
  const Ray a{{0, 0, 0}, {0, 0, 1}}, b{{1, 0, 0}, {1, 0, 1}};
  EXPECT_FALSE(TriangulateMidpoint(a, b).has_value());
  EXPECT_FALSE(TriangulateLinear(a, b).has_value());
  TriangulationOptions any_depth;
  any_depth.require_positive_depth = false;
  const auto behind = TriangulateLinear(a, b, any_depth);
  ASSERT_TRUE(behind.has_value());
  EXPECT_NEAR(behind->point.z(), -1.0, 1e-9);
  EXPECT_LT(behind->depth1, 0);
}

TEST(Triangulation, OptionsCheck) {
  TriangulationOptions options;
  EXPECT_NO_THROW(options.Check());
  options.min_parallax_deg = -1;
  EXPECT_THROW(options.Check(), OptionsError);
}

TEST(Triangulation, AngularError) {
  const Ray ray{{0, 0, 0}, {0, 0, 2}};
  EXPECT_NEAR(AngularErrorDeg(ray, {1, 0, 1}), 45.0, 1e-9);
  EXPECT_NEAR(RayAngleDeg({1, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
}

}  // namespace
}  // namespace viewseq
