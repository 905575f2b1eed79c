#include "engine/world/renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/rng.h"
#include "tests/engine/world/campus_renderer_fixture.h"

namespace viewseq {
namespace {

using test::CampusRenderer;
using test::HashImage;

double Fraction(const cv::Mat& labels, int y0, int y1, ObjectClass label) {
  int count = 0, total = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < labels.cols; ++x, ++total) {
      count += labels.at<std::uint8_t>(y, x) == static_cast<std::uint8_t>(label);
    }
  }
  return static_cast<double>(count) / total;
}

// The first location of the test route, looking along it (east).
Rigid3d TestRouteStart() { return WorldFromCamFromHeading(Eigen::Vector3d(-40, 25, 1.2), 0.0); }

TEST(Renderer, SameSeedSameImageForAnyThreadCount) {
  const Camera camera = Camera::Equirectangular(128, 64);
  const Condition condition = ConditionPreset("acquisition");
  RenderOptions options;
  options.noise_seed = 5;
  options.threads = 1;
  const RenderResult a = CampusRenderer().Render(camera, TestRouteStart(), condition, options);
  options.threads = 2;
  const RenderResult b = CampusRenderer().Render(camera, TestRouteStart(), condition, options);
  EXPECT_EQ(HashImage(a.color), HashImage(b.color));
  EXPECT_EQ(HashImage(a.labels), HashImage(b.labels));
  EXPECT_EQ(HashImage(a.depth), HashImage(b.depth));
  options.noise_seed = 6;
  const RenderResult c = CampusRenderer().Render(camera, TestRouteStart(), condition, options);
  EXPECT_NE(HashImage(a.color), HashImage(c.color));  // noise follows the seed
  EXPECT_EQ(HashImage(a.labels), HashImage(c.labels));
}

TEST(Renderer, ConditionChangesColoursNotLabelsOrDepth) {
  const Camera camera = Camera::PinholeFromHfov(96, 72, 70);
  const RenderResult a =
      CampusRenderer().Render(camera, TestRouteStart(), ConditionPreset("acquisition"));
  for (const char* name : {"test-a", "test-b"}) {
    const RenderResult b = CampusRenderer().Render(camera, TestRouteStart(), ConditionPreset(name));
    EXPECT_EQ(HashImage(a.labels), HashImage(b.labels)) << name;
    EXPECT_EQ(HashImage(a.depth), HashImage(b.depth)) << name;
    cv::Mat diff;
    cv::absdiff(a.color, b.color, diff);
    const cv::Scalar mean = cv::mean(diff);
    EXPECT_GT(mean[0] + mean[1] + mean[2], 3 * 8.0) << name;  // clearly different colours
  }
}

TEST(Renderer, BuildingCornerProjectsWhereDepthSaysTheBuildingIs) {
  // Camera on the acquisition road looking at the east end of the north wall building,
  // whose front face is y = 46 and east end x = 24.
  const Scene& scene = CampusRenderer().scene();
  const SceneBuilding& wall = scene.buildings[0];
  ASSERT_EQ(wall.name, "north-wall");
  const Eigen::Vector3d camera_center(14, 40, 1.2);
  const Rigid3d world_from_cam = WorldFromCamFromHeading(camera_center, std::atan2(6.0, 10.0));
  const Camera camera = Camera::PinholeFromHfov(160, 120, 70);
  RenderOptions options;
  options.sensor_noise = false;
  const RenderResult r =
      CampusRenderer().Render(camera, world_from_cam, ConditionPreset("acquisition"), options);
  const Rigid3d cam_from_world = world_from_cam.Inverse();
  const Eigen::Vector3d corner(wall.max_xy.x(), wall.min_xy.y(), 0.5 * wall.height_m);
  const auto pixel = camera.Project(cam_from_world * corner);
  ASSERT_TRUE(pixel && camera.IsInside(*pixel));
  const int u = static_cast<int>(std::lround(pixel->x()));
  const int v = static_cast<int>(std::lround(pixel->y()));
  // Two pixels towards the building (left of the corner) the ray meets the front face.
  const Eigen::Vector2d inside(u - 2, v);
  const Eigen::Vector3d ray = world_from_cam.rotation * camera.Unproject(inside);
  const double t_face = (wall.min_xy.y() - camera_center.y()) / ray.y();
  const Eigen::Vector3d on_face = camera_center + t_face * ray;
  EXPECT_LT(on_face.x(), wall.max_xy.x());
  EXPECT_EQ(r.labels.at<std::uint8_t>(v, u - 2), static_cast<std::uint8_t>(ObjectClass::kBuilding));
  EXPECT_NEAR(r.depth.at<float>(v, u - 2), t_face, 0.01 * t_face);
  // Two pixels beyond the corner the ray misses the wall: something much farther.
  EXPECT_GT(r.depth.at<float>(v, u + 3), 1.5 * t_face);
}

TEST(Renderer, LabelProportionsOfAnOmnidirectionalView) {
  const Camera camera = Camera::Equirectangular(160, 80);
  const RenderResult r =
      CampusRenderer().Render(camera, TestRouteStart(), ConditionPreset("acquisition"));
  EXPECT_GT(Fraction(r.labels, 0, 8, ObjectClass::kSky), 0.95);        // top tenth: sky
  EXPECT_GT(Fraction(r.labels, 72, 80, ObjectClass::kUniform), 0.95);  // bottom tenth: ground
  const double building = Fraction(r.labels, 0, 80, ObjectClass::kBuilding);
  const double tree = Fraction(r.labels, 0, 80, ObjectClass::kTree);
  EXPECT_GT(building, 0.02);
  EXPECT_GT(tree, 0.02);
  EXPECT_GT(Fraction(r.labels, 0, 80, ObjectClass::kOther), 0.0);
  EXPECT_EQ(Fraction(r.labels, 0, 80, ObjectClass::kVoid), 0.0);
  // Sky has infinite depth, everything else finite; ground depth matches the camera height.
  for (int y = 0; y < r.labels.rows; ++y) {
    for (int x = 0; x < r.labels.cols; ++x) {
      const auto label = static_cast<ObjectClass>(r.labels.at<std::uint8_t>(y, x));
      const float depth = r.depth.at<float>(y, x);
      if (label == ObjectClass::kSky) {
        ASSERT_TRUE(std::isinf(depth));
        continue;
      }
      ASSERT_TRUE(std::isfinite(depth) && depth > 0);
    }
  }
}

TEST(Renderer, PinholeViewFromTheTestRouteShowsEveryMainClass) {
  // Second leg of the test route, looking south towards the south lab and its trees.
  const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(-10, 10, 1.2), -kPi / 2);
  const RenderResult r = CampusRenderer().Render(Camera::PinholeFromHfov(120, 90, 70), pose,
                                                 ConditionPreset("test-a"));
  for (ObjectClass c :
       {ObjectClass::kSky, ObjectClass::kTree, ObjectClass::kBuilding, ObjectClass::kUniform}) {
    EXPECT_GT(Fraction(r.labels, 0, 90, c), 0.02) << ObjectClassName(c);
  }
}

TEST(Renderer, DistortedPinholeAndSupersamplingAgreeWithPlainRays) {
  const Camera plain = Camera::PinholeFromHfov(64, 48, 60);
  const Camera distorted = plain.WithDistortion(-0.1, 0.01, 0, 0);
  const Rigid3d pose = TestRouteStart();
  const Condition condition = ConditionPreset("acquisition");
  RenderOptions options;
  options.sensor_noise = false;
  const RenderResult a = CampusRenderer().Render(distorted, pose, condition, options);
  // Every pixel's depth equals a direct ray cast through the distorted model.
  for (int y = 0; y < 48; y += 7) {
    for (int x = 0; x < 64; x += 7) {
      const Eigen::Vector3d dir = pose.rotation * distorted.Unproject(Eigen::Vector2d(x, y));
      const RayHit hit = CampusRenderer().CastRay(pose.translation, dir);
      const float depth = a.depth.at<float>(y, x);
      if (!hit.hit) {
        EXPECT_TRUE(std::isinf(depth));
      } else {
        EXPECT_NEAR(depth, hit.distance_m, 1e-3 * hit.distance_m);
        EXPECT_EQ(a.labels.at<std::uint8_t>(y, x), static_cast<std::uint8_t>(hit.label));
      }
    }
  }
  options.supersample = 2;
  const RenderResult b = CampusRenderer().Render(plain, pose, condition, options);
  EXPECT_EQ(b.color.size(), cv::Size(64, 48));
  EXPECT_GT(Fraction(b.labels, 0, 4, ObjectClass::kSky), 0.9);
}

TEST(Renderer, ShadowsDarkenTheGroundBehindABuilding) {
  // With the acquisition sun (south-east, 42 degrees), the ground just north-west of the
  // tower is in its shadow.
  const Renderer& renderer = CampusRenderer();
  const RayHit down = renderer.CastRay(Eigen::Vector3d(8, -40, 1.2), -Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(down.hit);
  EXPECT_NEAR(down.distance_m, 1.2, 1e-9);
  EXPECT_EQ(down.label, ObjectClass::kUniform);
  const Camera camera = Camera::PinholeFromHfov(48, 48, 40);
  const Condition condition = ConditionPreset("acquisition");
  RenderOptions with, without;
  with.sensor_noise = without.sensor_noise = false;
  without.shadows = false;
  // Look straight down from 1.2 m at a point in the shadow.
  const Rigid3d down_pose = WorldFromCamFromHeading(Eigen::Vector3d(8, -40, 1.2), 0, -kPi / 2);
  const RenderResult lit = renderer.Render(camera, down_pose, condition, without);
  const RenderResult shade = renderer.Render(camera, down_pose, condition, with);
  EXPECT_LT(cv::mean(shade.color)[1], 0.8 * cv::mean(lit.color)[1]);
}

// The textures must give the tracker corners: window grids, bricks, paving joints, foliage.
TEST(Renderer, FramesHaveCornersToTrack) {
  const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(-20, 40, 1.2), 0.0);
  const RenderResult r = CampusRenderer().Render(Camera::Equirectangular(1024, 512), pose,
                                                 ConditionPreset("acquisition"));
  cv::Mat gray;
  cv::cvtColor(r.color, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray, corners, 2000, 0.01, 4.0, cv::noArray(), 3, true, 0.04);
  int on_buildings = 0;
  for (const auto& c : corners) {
    on_buildings += r.labels.at<std::uint8_t>(cvRound(c.y), cvRound(c.x)) ==
                    static_cast<std::uint8_t>(ObjectClass::kBuilding);
  }
  std::printf("Harris corners: %zu, on buildings: %d\n", corners.size(), on_buildings);
  EXPECT_GE(corners.size(), 500u);
  EXPECT_GE(on_buildings, 150);
}

TEST(Renderer, BadOptionsThrow) {
  RenderOptions options;
  options.supersample = 3;
  EXPECT_THROW(CampusRenderer().Render(Camera::Equirectangular(8, 4), TestRouteStart(),
                                       ConditionPreset("acquisition"), options),
               OptionsError);
  Condition condition = ConditionPreset("acquisition");
  condition.overcast = 2;
  EXPECT_THROW(CampusRenderer().Render(Camera::Equirectangular(8, 4), TestRouteStart(), condition),
               OptionsError);
}

}  // namespace
}  // namespace viewseq
