#include "engine/geometry/camera.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

// Random unit vector, uniform on the sphere.
Eigen::Vector3d RandomDirection(Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
  return v.normalized();
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return RadToDeg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

void ExpectRoundTrips(const Camera& camera, int samples, Rng& rng) {
  int projected = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d direction = RandomDirection(rng);
    const auto pixel = camera.Project(3.7 * direction);
    if (camera.model() == CameraModel::kPinhole) {
      if (direction.z() <= 1e-9) {
        EXPECT_FALSE(pixel.has_value());
        continue;
      }
      // Keep to the region where distortion is invertible (inside a 120 degree cone).
      if (direction.z() < 0.5) continue;
    }
    ASSERT_TRUE(pixel.has_value());
    ++projected;
    const Eigen::Vector3d back = camera.Unproject(*pixel);
    EXPECT_NEAR(back.norm(), 1.0, 1e-12);
    EXPECT_LT(AngleDeg(back, direction), 1e-7) << camera.ToString();
    // And pixel -> ray -> pixel.
    const auto again = camera.Project(back);
    ASSERT_TRUE(again.has_value());
    EXPECT_LT((*again - *pixel).norm(), 1e-6);
  }
  EXPECT_GT(projected, samples / 10);
}

TEST(Camera, PinholeRoundTripsOnRandomRays) {
  Rng rng = MakeRng(DefaultSeed(), 1);
  ExpectRoundTrips(Camera::Pinhole(640, 480, 500, 510, 320.5, 239.5), 2000, rng);
  ExpectRoundTrips(Camera::PinholeFromHfov(300, 200, 90), 2000, rng);
}

TEST(Camera, DistortedPinholeRoundTripsOnRandomRays) {
  Rng rng = MakeRng(DefaultSeed(), 2);
  const Camera camera =
      Camera::Pinhole(640, 480, 500, 500, 320, 240).WithDistortion(-0.2, 0.05, 0.001, -0.0005);
  ExpectRoundTrips(camera, 3000, rng);
  // Distortion actually moves pixels.
  const auto distorted = camera.Project(Eigen::Vector3d(0.5, 0.3, 1));
  const auto plain = Camera::Pinhole(640, 480, 500, 500, 320, 240).Project({0.5, 0.3, 1});
  EXPECT_GT((*distorted - *plain).norm(), 5.0);
}

TEST(Camera, EquirectRoundTripsOnRandomRays) {
  Rng rng = MakeRng(DefaultSeed(), 3);
  ExpectRoundTrips(Camera::Equirectangular(2048, 1024), 5000, rng);
  ExpectRoundTrips(Camera::Equirectangular(37, 19), 2000, rng);
}

TEST(Camera, EquirectSeamAndPoles) {
  const Camera camera = Camera::Equirectangular(1000, 500);
  // Just either side of the seam (longitude +-pi, straight behind).
  for (double epsilon : {1e-6, 1e-3, 0.01}) {
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d d(sign * std::sin(epsilon), 0.1, -std::cos(epsilon));
      const auto pixel = camera.Project(d);
      ASSERT_TRUE(pixel.has_value());
      EXPECT_TRUE(camera.IsInside(*pixel)) << pixel->transpose();
      EXPECT_LT(AngleDeg(camera.Unproject(*pixel), d.normalized()), 1e-7);
    }
  }
  // The seam is straight behind: longitude -pi (x slightly negative) is the left border, +pi
  // (x slightly positive) the right border.
  EXPECT_LT(camera.Project({-1e-3, 0, -1})->x(), 0.0);
  EXPECT_GT(camera.Project({1e-3, 0, -1})->x(), 998.0);
  // Exactly behind (atan2 gives +pi or -pi by the sign of zero) is inside, at the left border.
  for (double x : {0.0, -0.0}) {
    const auto behind = camera.Project({x, 0.2, -1});
    EXPECT_TRUE(camera.IsInside(*behind)) << behind->transpose();
    EXPECT_NEAR(behind->x(), -0.5, 1e-9);
  }
  // Poles: straight up (-y) maps to the top border, down to the bottom, at any longitude.
  for (double longitude : {-3.0, -1.0, 0.0, 2.0}) {
    const double tilt = 1e-9;
    const Eigen::Vector3d up(tilt * std::sin(longitude), -1, tilt * std::cos(longitude));
    const auto top = camera.Project(up);
    ASSERT_TRUE(top.has_value());
    EXPECT_NEAR(top->y(), -0.5, 1e-4);
    EXPECT_LT(AngleDeg(camera.Unproject(*top), up.normalized()), 1e-6);
    const auto bottom = camera.Project(Eigen::Vector3d(up.x(), 1, up.z()));
    EXPECT_NEAR(bottom->y(), 499.5, 1e-4);
  }
  // Forward is the image centre.
  const auto centre = camera.Project({0, 0, 1});
  EXPECT_NEAR(centre->x(), 499.5, 1e-9);
  EXPECT_NEAR(centre->y(), 249.5, 1e-9);
  // Right (+x) is a quarter turn to the right of the centre.
  EXPECT_NEAR(camera.Project({1, 0, 0})->x(), 749.5, 1e-9);
}

TEST(Camera, ParseAndToStringRoundTrip) {
  for (const Camera& camera :
       {Camera::Equirectangular(2048, 1024), Camera::Pinhole(640, 480, 500.25, 501, 319.5, 240),
        Camera::Pinhole(64, 48, 50, 50, 32, 24).WithDistortion(-0.1, 0.01, 1e-4, -2e-4)}) {
    EXPECT_EQ(Camera::Parse(camera.ToString()), camera) << camera.ToString();
  }
  const Camera hfov = Camera::Parse("pinhole:640x480:hfov=90");
  EXPECT_NEAR(hfov.fx(), 320.0, 1e-9);
  EXPECT_NEAR(hfov.HorizontalFovDeg(), 90.0, 1e-9);
}

TEST(Camera, ParseRefusesMalformedText) {
  for (const char* text : {"fisheye:640x480", "equirect:640", "equirect:0x10", "pinhole:640x480",
                           "pinhole:640x480:hfov=200", "pinhole:640x480:fx=1,fy=1,cx=0",
                           "pinhole:640x480:hfov=nan", "pinhole:640x480:zoom=2"}) {
    EXPECT_THROW(Camera::Parse(text), InputError) << text;
  }
}

TEST(Camera, PinholeBehindIsRefused) {
  const Camera camera = Camera::PinholeFromHfov(100, 100, 60);
  EXPECT_FALSE(camera.Project({0, 0, -1}).has_value());
  EXPECT_FALSE(camera.Project({1, 0, 0}).has_value());
  EXPECT_FALSE(Camera::Equirectangular(10, 5).Project({0, 0, 0}).has_value());
}

}  // namespace
}  // namespace viewseq
