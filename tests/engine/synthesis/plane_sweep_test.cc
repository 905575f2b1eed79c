#include "engine/synthesis/plane_sweep.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "engine/geometry/camera.h"

namespace viewseq::synthesis_detail {
namespace {

// The wall x = kWallX with a smooth texture; the rest of the world is a uniform sky.
constexpr double kWallX = 20.0;

double WallGrey(double y, double z) {
  return 128 + 50 * std::sin(1.7 * y) * std::cos(2.3 * z) + 25 * std::sin(0.9 * y + 1.3 * z);
}

// Camera axes in the world: z (forward) along +x, y (down) along -z.
Eigen::Matrix3d FacingWall() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  return r;
}

// A panorama of the wall from `centre`, rendered through the camera model itself.
cv::Mat RenderPanorama(const Camera& camera, const Rigid3d& world_from_cam) {
  cv::Mat image(camera.height(), camera.width(), CV_8UC3);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const Eigen::Vector3d d = world_from_cam.rotation * camera.Unproject(Eigen::Vector2d(u, v));
      double grey = 200;  // sky
      if (d.x() > 1e-6) {
        const double t = (kWallX - world_from_cam.translation.x()) / d.x();
        const Eigen::Vector3d hit = world_from_cam.translation + t * d;
        if (std::abs(hit.y()) < 30 && hit.z() > 0 && hit.z() < 15)
          grey = WallGrey(hit.y(), hit.z());
      }
      image.at<cv::Vec3b>(v, u) = cv::Vec3b::all(static_cast<uchar>(std::clamp(grey, 0.0, 255.0)));
    }
  }
  return image;
}

struct SweepScene {
  std::vector<Keyframe> keyframes;
  std::unique_ptr<KeyframeImages> images;
};

SweepScene MakeScene() {
  SweepScene s;
  const Camera camera = Camera::Equirectangular(1024, 512);
  std::vector<cv::Mat> images;
  for (int k = 0; k < 9; ++k) {
    Keyframe kf;
    kf.id = k;
    kf.camera = camera;
    kf.world_from_cam = Rigid3d(FacingWall(), Eigen::Vector3d(0, -8 + 2.0 * k, 1.2));
    images.push_back(RenderPanorama(camera, kf.world_from_cam));
    s.keyframes.push_back(kf);
  }
  s.images = std::make_unique<KeyframeImages>(std::move(images));
  return s;
}

// Sample rays (camera frame, z = 1) of a window of a 320x240 view, 90 degrees wide.
std::vector<Eigen::Vector3d> WindowRays(int x0, int y0, int size) {
  const Camera view = Camera::PinholeFromHfov(320, 240, 90);
  std::vector<Eigen::Vector3d> rays;
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 6; ++i) {
      const double u = x0 + (i + 0.5) * size / 6.0 - 0.5, v = y0 + (j + 0.5) * size / 6.0 - 0.5;
      rays.push_back(Eigen::Vector3d((u - view.cx()) / view.fx(), (v - view.cy()) / view.fy(), 1));
    }
  }
  return rays;
}

// A view 8 m nearer the wall than the road of keyframes sees it at 12 m: the sweep finds that
// depth where the three images agree, and nothing in the uniform sky above the wall.
TEST(PlaneSweep, FindsTheWallTheMapHasNoPointsOn) {
  const SweepScene scene = MakeScene();
  const SweepSources sources = ChooseSweepSources(scene.keyframes, 4, 4.0);
  EXPECT_EQ(sources.partners[0], 2);
  EXPECT_EQ(sources.partners[1], 6);
  const Rigid3d view(FacingWall(), Eigen::Vector3d(8, 1, 1.2));
  const std::vector<double> depths = SweepDepths(5, 160, 16);
  const SweepResult wall = SweepWindowDepth(*scene.images, scene.keyframes, sources, view,
                                            WindowRays(144, 104, 32), depths, 4, 0.7, 0.15);
  EXPECT_NEAR(wall.depth, kWallX - 8, 0.15 * (kWallX - 8)) << wall.score;
  EXPECT_GT(wall.score, wall.infinity_score + 0.15);
  // Looking well above the wall's top (15 m): sky only, no texture, no depth.
  const Rigid3d up(Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitY()) * FacingWall(),
                   Eigen::Vector3d(8, 1, 1.2));
  const SweepResult sky = SweepWindowDepth(*scene.images, scene.keyframes, sources, up,
                                           WindowRays(144, 20, 32), depths, 4, 0.7, 0.15);
  EXPECT_EQ(sky.depth, 0);
}

// Without a partner far enough away there is nothing to compare: no depth.
TEST(PlaneSweep, NeedsAPartner) {
  const SweepScene scene = MakeScene();
  const SweepSources sources = ChooseSweepSources(scene.keyframes, 4, 100.0);
  EXPECT_EQ(sources.partners[0], -1);
  EXPECT_EQ(sources.partners[1], -1);
  const Rigid3d view(FacingWall(), Eigen::Vector3d(8, 1, 1.2));
  EXPECT_EQ(SweepWindowDepth(*scene.images, scene.keyframes, sources, view,
                             WindowRays(144, 104, 32), SweepDepths(5, 160, 16), 4, 0.7, 0.15)
                .depth,
            0);
}

TEST(PlaneSweep, DepthsAreGeometric) {
  const std::vector<double> d = SweepDepths(5, 160, 16);
  ASSERT_EQ(d.size(), 16u);
  EXPECT_DOUBLE_EQ(d.front(), 5);
  EXPECT_NEAR(d.back(), 160, 1e-9);
  EXPECT_NEAR(d[2] / d[1], d[1] / d[0], 1e-12);
}

}  // namespace
}  // namespace viewseq::synthesis_detail
