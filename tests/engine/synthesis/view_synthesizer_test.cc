#include "engine/synthesis/view_synthesizer.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/object_class.h"
#include "engine/core/rng.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_quality.h"
#include "tests/memory_cap.h"

namespace viewseq {
namespace {

// A scene made in the test: one textured plane Z = kPlaneZ (world frame with the new camera
// at the origin looking along +Z) in front of a sky whose colour depends only on direction.
constexpr double kPlaneZ = 10.0;

cv::Vec3b PlaneColour(double x, double y) {
  auto channel = [&](double phase) {
    const double v = 128 + 55 * std::sin(x * 2 * kPi / 0.9 + phase) * std::cos(y * 2 * kPi / 0.7) +
                     40 * std::sin((x + 0.6 * y) * 2 * kPi / 2.3 + 2 * phase);
    return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
  };
  return cv::Vec3b(channel(0), channel(1.3), channel(2.1));
}

cv::Vec3b SkyColour(const Eigen::Vector3d& d) {
  const Eigen::Vector3d u = d.normalized();
  auto channel = [&](double phase) {
    const double v = 128 + 60 * std::sin(8 * u.x() + phase) * std::cos(6 * u.y()) + 30 * u.z();
    return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
  };
  return cv::Vec3b(channel(0.2), channel(1.1), channel(2.5));
}

// Renders the scene (plane only when `with_plane`, sky elsewhere) through any camera.
cv::Mat RenderScene(const Camera& camera, const Rigid3d& world_from_cam, bool with_plane,
                    cv::Mat* labels = nullptr) {
  cv::Mat image(camera.height(), camera.width(), CV_8UC3);
  if (labels) *labels = cv::Mat(camera.height(), camera.width(), CV_8UC1);
  for (int v = 0; v < camera.height(); ++v) {
    for (int u = 0; u < camera.width(); ++u) {
      const Eigen::Vector3d ray = world_from_cam.rotation * camera.Unproject(Eigen::Vector2d(u, v));
      const Eigen::Vector3d& o = world_from_cam.translation;
      const double s = std::abs(ray.z()) > 1e-9 ? (kPlaneZ - o.z()) / ray.z() : -1;
      const bool hit = with_plane && s > 0;
      if (hit) {
        const Eigen::Vector3d p = o + s * ray;
        image.at<cv::Vec3b>(v, u) = PlaneColour(p.x(), p.y());
      } else {
        image.at<cv::Vec3b>(v, u) = SkyColour(ray);
      }
      if (labels) {
        labels->at<std::uint8_t>(v, u) =
            static_cast<std::uint8_t>(hit ? ObjectClass::kBuilding : ObjectClass::kSky);
      }
    }
  }
  return image;
}

Rigid3d Pose(double x, double y, double z, double yaw_deg, double pitch_deg = 0) {
  // Camera looking along +Z, turned about the world's -Y axis (y is down) by yaw.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(DegToRad(pitch_deg), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return Rigid3d(R, Eigen::Vector3d(x, y, z));
}

struct PlaneMap {
  Map map;
  std::shared_ptr<KeyframeImages> images;
};

// Map points on the plane (only where |x|, |y| < extent) and keyframes rendered directly.
PlaneMap MakePlaneMap(const std::vector<std::pair<Camera, Rigid3d>>& keyframes, int point_count,
                      double extent = 12.0) {
  PlaneMap result;
  Rng rng = MakeRng(DefaultSeed(), 21);
  std::uniform_real_distribution<double> coord(-extent, extent);
  for (int i = 0; i < point_count; ++i) {
    MapPoint p;
    p.point_in_world = Eigen::Vector3d(coord(rng), coord(rng), kPlaneZ);
    result.map.points.push_back(p);
  }
  std::vector<cv::Mat> images, labels;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    Keyframe keyframe;
    keyframe.id = static_cast<int>(k);
    keyframe.camera = keyframes[k].first;
    keyframe.world_from_cam = keyframes[k].second;
    result.map.keyframes.push_back(keyframe);
    cv::Mat l;
    images.push_back(RenderScene(keyframe.camera, keyframe.world_from_cam, true, &l));
    labels.push_back(l);
  }
  result.map.bucket_size_m = 1.0;
  result.images = std::make_shared<KeyframeImages>(images, labels);
  return result;
}

SynthesisOptions SmallOptions() {
  SynthesisOptions options;
  options.camera = Camera::PinholeFromHfov(320, 240, 70);
  options.window_px = 16;
  return options;
}

TEST(ViewSynthesizer, PlaneViewFromAnotherPoseMatchesDirectRender) {
  const Rigid3d target = Pose(0, 0, 0, 0);
  // A pinhole keyframe behind and to the side, and an equirectangular one.
  for (const bool equirect : {false, true}) {
    const Camera kf_camera =
        equirect ? Camera::Equirectangular(2048, 1024) : Camera::PinholeFromHfov(480, 360, 90);
    const PlaneMap scene = MakePlaneMap({{kf_camera, Pose(1.0, -0.4, -3.0, 8, 3)}}, 20000);
    const ViewSynthesizer synthesizer(scene.map, scene.images, SmallOptions());
    const GeneratedView view = synthesizer.Generate(target);
    const cv::Mat actual = RenderScene(SmallOptions().camera, target, true);
    EXPECT_EQ(view.unfilled_pixels, 0);
    EXPECT_EQ(view.empty_windows, 0);
    for (const WindowRecord& w : view.windows) {
      EXPECT_EQ(w.rule, FillRule::kHomography);
      EXPECT_NEAR(w.plane_depth_m, kPlaneZ, 1e-9);
    }
    const double ssim = Ssim(view.image, actual);
    const double psnr = Psnr(view.image, actual);
    EXPECT_GT(ssim, 0.97) << (equirect ? "equirect" : "pinhole");
    std::printf("plane %s: SSIM %.4f PSNR %.2f\n", equirect ? "equirect" : "pinhole", ssim, psnr);
    EXPECT_GT(psnr, 30.0) << (equirect ? "equirect" : "pinhole");
    // The labels come along with the same mapping.
    ASSERT_FALSE(view.labels.empty());
    EXPECT_EQ(cv::countNonZero(view.labels != static_cast<int>(ObjectClass::kBuilding)), 0);
    // The scaling baseline from the same keyframe is clearly worse (wrong centre).
    const ScalingSynthesizer scaling(scene.map, scene.images, {SmallOptions().camera, 13.0});
    const GeneratedView scaled = scaling.Generate(target);
    EXPECT_LT(Ssim(scaled.image, actual), ssim - 0.2);
  }
}

TEST(ViewSynthesizer, ACameraOfMoreThanTheLargestImageIsRefusedBeforeAllocating) {
  // 60000 x 60000 asked OpenCV for 10.8 GB and ended in its raw "Failed to allocate".
  const PlaneMap scene =
      MakePlaneMap({{Camera::PinholeFromHfov(96, 72, 90), Pose(0, 0, -3, 0)}}, 500);
  const ViewSynthesizer synthesizer(scene.map, scene.images, SmallOptions());
  const ScalingSynthesizer scaling(scene.map, scene.images, {SmallOptions().camera, 13.0});
  const Camera huge = Camera::PinholeFromHfov(60000, 60000, 60);
  const test::MemoryCap cap(256u << 20);
  EXPECT_THROW(synthesizer.Generate(Pose(0, 0, 0, 0), huge), InputError);
  EXPECT_THROW(scaling.Generate(Pose(0, 0, 0, 0), huge), InputError);
  // The largest allowed size is not refused by the check (8192 x 4096).
  EXPECT_NO_THROW(CheckImagePixels(Camera::PinholeFromHfov(8192, 4096, 60)));
  EXPECT_THROW(CheckImagePixels(Camera::PinholeFromHfov(8192, 4097, 60)), InputError);
  SynthesisOptions options = SmallOptions();
  options.camera = huge;
  EXPECT_THROW(options.Check(), OptionsError);
}

TEST(ViewSynthesizer, TiltedPlaneIsApproximatedWindowByWindow) {
  // The new view looks at the plane obliquely: the window planes are parallel to the image,
  // not to the plane, so the result is close but not exact.
  const Rigid3d target = Pose(0.5, 0, 1, 25);
  const PlaneMap scene = MakePlaneMap(
      {{Camera::PinholeFromHfov(640, 480, 110), Pose(-1.0, 0.3, -2.0, 10)}}, 40000, 20);
  const ViewSynthesizer synthesizer(scene.map, scene.images, SmallOptions());
  const GeneratedView view = synthesizer.Generate(target);
  const cv::Mat actual = RenderScene(SmallOptions().camera, target, true);
  const double ssim = Ssim(view.image, actual);
  EXPECT_EQ(view.unfilled_pixels, 0);
  EXPECT_GT(ssim, 0.8) << "unfilled " << view.unfilled_pixels << " empty " << view.empty_windows;
}

TEST(ViewSynthesizer, HomographyRecordsReproduceTheWarp) {
  for (const bool equirect : {false, true}) {
    const Camera kf_camera =
        equirect ? Camera::Equirectangular(1024, 512) : Camera::PinholeFromHfov(480, 360, 90);
    const Rigid3d kf_pose = Pose(1.0, -0.4, -3.0, 8, 3);
    const PlaneMap scene = MakePlaneMap({{kf_camera, kf_pose}}, 20000);
    const SynthesisOptions options = SmallOptions();
    const ViewSynthesizer synthesizer(scene.map, scene.images, options);
    const Rigid3d target = Pose(0.2, 0.1, 0.5, -5);
    const GeneratedView view = synthesizer.Generate(target);
    double max_corner_error = 0, max_pixel_error = 0, max_plane_error = 0;
    for (const WindowRecord& w : view.windows) {
      ASSERT_EQ(w.rule, FillRule::kHomography);
      const std::vector<Eigen::Vector2d> engine =
          EngineSamplePositions(w, kf_camera, options.mapping_grid_px);
      ASSERT_EQ(engine.size(), static_cast<std::size_t>(w.rect.area()));
      const Eigen::Matrix3d virtual_from_source = w.source_from_virtual.transpose();
      for (int y = 0; y < w.rect.height; ++y) {
        for (int x = 0; x < w.rect.width; ++x) {
          const Eigen::Vector2d pixel(w.rect.x + x, w.rect.y + y);
          const auto exact = SourcePixelOf(w, kf_camera, pixel);
          ASSERT_TRUE(exact.has_value());
          Eigen::Vector2d e = engine[y * w.rect.width + x];
          if (equirect)
            e.x() -= kf_camera.width() * std::round((e.x() - exact->x()) / kf_camera.width());
          const double error = (e - *exact).norm();
          max_pixel_error = std::max(max_pixel_error, error);
          const bool corner =
              (x == 0 || x == w.rect.width - 1) && (y == 0 || y == w.rect.height - 1);
          if (corner) {
            max_corner_error = std::max(max_corner_error, error);
            // H maps the window corner to the virtual view exactly: compare with projecting
            // the point of the window's plane n . X = d (fronto-parallel at the plane depth,
            // or fitted to the window's points) seen through the corner.
            const Eigen::Vector3d ray =
                options.camera.K().inverse() * Eigen::Vector3d(pixel.x(), pixel.y(), 1);
            const Eigen::Vector3d in_cam = w.plane_distance_m / w.plane_normal.dot(ray) * ray;
            const Eigen::Vector3d on_plane = target * in_cam;
            const Eigen::Vector3d in_virtual = virtual_from_source * (kf_pose.Inverse() * on_plane);
            const Eigen::Vector3d q = w.virtual_K * in_virtual;
            const Eigen::Vector3d h = w.homography * Eigen::Vector3d(pixel.x(), pixel.y(), 1);
            max_plane_error = std::max(max_plane_error, (q.hnormalized() - h.hnormalized()).norm());
          }
        }
      }
    }
    EXPECT_LT(max_corner_error, 1e-3) << equirect;
    EXPECT_LT(max_pixel_error, equirect ? 0.05 : 1e-3) << equirect;
    EXPECT_LT(max_plane_error, 1e-6) << equirect;
  }
}

TEST(ViewSynthesizer, SkyWindowsUseTheRotationRule) {
  // Points only on the lower part of the plane; the new view looks up, so its upper windows
  // see no points. Keyframes at the new view's centre see the sky exactly as the new view.
  PlaneMap scene = MakePlaneMap({{Camera::PinholeFromHfov(480, 360, 100), Pose(0, 0, 0, 3)},
                                 {Camera::PinholeFromHfov(480, 360, 100), Pose(0, 0, -0.5, 4.5)},
                                 {Camera::PinholeFromHfov(480, 360, 100), Pose(0, 0, -8, 0.5)},
                                 {Camera::PinholeFromHfov(480, 360, 100), Pose(0, 0, 0, 30)}},
                                0);
  // Points on the plane below the horizon of the new view only.
  Rng rng = MakeRng(DefaultSeed(), 22);
  std::uniform_real_distribution<double> x(-10, 10), y(3, 10);
  for (int i = 0; i < 3000; ++i) {
    MapPoint p;
    p.point_in_world = Eigen::Vector3d(x(rng), y(rng), kPlaneZ);
    scene.map.points.push_back(p);
  }
  // Sky-only keyframe images (directional texture), so rotation-only copies are exact.
  std::vector<cv::Mat> images;
  for (const Keyframe& k : scene.map.keyframes) {
    images.push_back(RenderScene(k.camera, k.world_from_cam, false));
  }
  SynthesisOptions options = SmallOptions();
  options.neighbour_depth_min = 0;  // the sky rule itself, not the neighbours' planes
  const ViewSynthesizer synthesizer(scene.map, std::make_shared<KeyframeImages>(images), options);
  const Rigid3d target = Pose(0, 0, 0, 0);
  const GeneratedView view = synthesizer.Generate(target);
  const cv::Mat actual = RenderScene(options.camera, target, false);
  int sky = 0;
  for (const WindowRecord& w : view.windows) {
    if (w.point_count > 0) continue;
    ++sky;
    EXPECT_EQ(w.rule, FillRule::kSkyRotation);
    // Keyframes 0 and 1 are within 5 degrees; keyframe 0 is the nearer (keyframe 2 is
    // closer in direction but 8 m away... and still within 5 degrees: nearest wins).
    EXPECT_EQ(w.source_keyframe, 0);
    EXPECT_NEAR(w.direction_angle_deg, 3.0, 1e-6);
    const double psnr = Psnr(view.image(w.rect), actual(w.rect));
    EXPECT_GT(psnr, 35.0);
  }
  EXPECT_GT(sky, 10);
  EXPECT_EQ(view.empty_windows, sky);

  // No keyframe within 5 degrees: the closest in direction, marked.
  const GeneratedView turned = synthesizer.Generate(Pose(0, 0, 0, 12));
  for (const WindowRecord& w : turned.windows) {
    if (w.point_count > 0) continue;
    EXPECT_EQ(w.rule, FillRule::kSkyRotationBeyond5Deg);
    EXPECT_EQ(w.source_keyframe, 1);  // 4.5 degrees vs 12: 7.5 degrees off
  }
  EXPECT_FALSE(turned.warnings.empty());

  // A pose that sees no point at all: every window by the rotation rule, with a warning.
  const GeneratedView away = synthesizer.Generate(Pose(0, 0, 0, 180));
  EXPECT_EQ(away.points_in_view, 0);
  EXPECT_EQ(away.empty_windows, static_cast<int>(away.windows.size()));
  EXPECT_FALSE(away.warnings.empty());
  EXPECT_FALSE(away.image.empty());
}

TEST(ViewSynthesizer, SourceChoiceNearestOrClosestInDirection) {
  // Keyframe 0 stands 6 m to the side, near the plane (nearest to the central patches);
  // keyframe 1 stands 3 m behind the new camera on its axis (farther, same direction).
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const PlaneMap scene =
      MakePlaneMap({{equirect, Pose(6, 0, 5, 0)}, {equirect, Pose(0, 0, -3, 0)}}, 4000);
  SynthesisOptions options = SmallOptions();
  const Rigid3d target = Pose(0, 0, 0, 0);
  const cv::Mat actual = RenderScene(options.camera, target, true);
  int central[2] = {0, 0};
  for (SourceChoice choice : {SourceChoice::kNearest, SourceChoice::kAngle}) {
    options.source_choice = choice;
    const ViewSynthesizer synthesizer(scene.map, scene.images, options);
    const GeneratedView view = synthesizer.Generate(target);
    int homography = 0, from_side = 0;
    for (const WindowRecord& w : view.windows) {
      if (w.rule != FillRule::kHomography) continue;
      ++homography;
      from_side += w.source_keyframe == 0;
    }
    ASSERT_GT(homography, 200);
    const int c = choice == SourceChoice::kNearest ? 0 : 1;
    central[c] = from_side;
    if (choice == SourceChoice::kAngle) {
      EXPECT_EQ(from_side, 0);  // every window from the keyframe on the axis
    }
    // The plane is exactly planar, so either choice reproduces it.
    EXPECT_GT(Ssim(view.image, actual), 0.8);
  }
  EXPECT_GT(central[0], 50);  // the nearest rule takes many windows from the side keyframe
  EXPECT_THROW(SourceChoiceFromName("farthest"), InputError);
  EXPECT_EQ(SourceChoiceFromName("nearest"), SourceChoice::kNearest);
}

TEST(ViewSynthesizer, AngleRuleSkipsKeyframesBeyondTheReach) {
  // The plane of SourceChoiceNearestOrClosestInDirection, 10 m ahead, seen by a keyframe
  // 6 m to the side and 5 m ahead and by one 40 m behind the view on its axis (closest in
  // direction, four times the view's distance from the patches). The angle rule takes the one
  // behind; with a reach of 2 it ranks after the one beside, which every window takes.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const PlaneMap scene =
      MakePlaneMap({{equirect, Pose(6, 0, 5, 0)}, {equirect, Pose(0, 0, -40, 0)}}, 4000);
  SynthesisOptions options = SmallOptions();
  options.source_choice = SourceChoice::kAngle;
  const Rigid3d target = Pose(0, 0, 0, 0);
  int windows[2] = {0, 0}, from_side[2] = {0, 0};
  for (int within = 0; within < 2; ++within) {
    options.angle_source_reach = within == 1 ? 2.0 : 0.0;
    const GeneratedView view = ViewSynthesizer(scene.map, scene.images, options).Generate(target);
    for (const WindowRecord& w : view.windows) {
      if (w.rule != FillRule::kHomography) continue;
      ++windows[within];
      from_side[within] += w.source_keyframe == 0 ? 1 : 0;
    }
  }
  ASSERT_GT(windows[0], 200);
  EXPECT_EQ(windows[1], windows[0]);
  EXPECT_EQ(from_side[0], 0) << "without the reach, from behind";
  EXPECT_EQ(from_side[1], windows[1]) << "within the reach, from the side";
  options.angle_source_reach = 0.5;
  EXPECT_THROW(options.Check(), OptionsError);
}

TEST(ViewSynthesizer, BlockedLinesOfSightTryTheKeyframesNearestThePatch) {
  // The plane 10 m ahead, seen by a keyframe 3 m behind the view on its axis (the angle
  // rule's choice) and by one 6 m to the side and 5 m ahead. A wall of map points 1.5 m in
  // front of the one behind (behind the view, out of its sight) crosses every line from it
  // to the plane. With the rule's first candidate only, the blocked keyframe stands; with
  // line_of_sight_nearest the one beside the patches, whose lines are clear, is taken.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  PlaneMap scene =
      MakePlaneMap({{equirect, Pose(0, 0, -3, 0)}, {equirect, Pose(6, 0, 5, 0)}}, 4000);
  for (double x = -1.2; x <= 1.2; x += 0.02) {  // the lines cross it within 0.85 m of the axis
    for (double y = -1.2; y <= 1.2; y += 0.02) {
      MapPoint p;
      p.point_in_world = Eigen::Vector3d(x, y, -1.5);
      scene.map.points.push_back(p);
    }
  }
  SynthesisOptions options = SmallOptions();
  options.source_choice = SourceChoice::kAngle;
  options.line_of_sight_candidates = 1;
  const Rigid3d target = Pose(0, 0, 0, 0);
  int windows[2] = {0, 0}, from_side[2] = {0, 0}, blocked[2] = {0, 0};
  for (int nearest = 0; nearest < 2; ++nearest) {
    options.line_of_sight_nearest = nearest == 1 ? 16 : 0;
    const GeneratedView view = ViewSynthesizer(scene.map, scene.images, options).Generate(target);
    for (const WindowRecord& w : view.windows) {
      if (w.rule != FillRule::kHomography) continue;
      ++windows[nearest];
      from_side[nearest] += w.source_keyframe == 1 ? 1 : 0;
      blocked[nearest] += w.line_of_sight_points > 0 ? 1 : 0;
    }
  }
  ASSERT_GT(windows[0], 200);
  EXPECT_EQ(windows[1], windows[0]);
  EXPECT_EQ(from_side[0], 0) << "the rule's first candidate, behind the wall";
  EXPECT_EQ(blocked[0], windows[0]);
  EXPECT_EQ(from_side[1], windows[1]) << "the keyframe beside the patches";
  EXPECT_EQ(blocked[1], 0);
  options.line_of_sight_nearest = -1;
  EXPECT_THROW(options.Check(), OptionsError);
}

TEST(ViewSynthesizer, PointsTheViewSeesInFrontOfAPatchDoNotBlockASource) {
  // The plane 10 m ahead, seen by a keyframe 0.1 m beside the view (the angle rule's choice)
  // and by one 6 m to the side and 5 m ahead. One map point per window 4 m out on the
  // window's centre ray: fewer than a quarter of the window's points, so the window's plane
  // stays at 10 m and the point stands in front of it, inside the view's own pyramid to the
  // patch and the beside keyframe's. Counted as in the way, it sends every window to the
  // keyframe to the side; not counted, the keyframe beside the viewpoint sees what the view
  // sees and keeps them.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  PlaneMap scene =
      MakePlaneMap({{equirect, Pose(0.1, 0, 0, 0)}, {equirect, Pose(6, 0, 5, 0)}}, 40000);
  SynthesisOptions options = SmallOptions();
  options.source_choice = SourceChoice::kAngle;
  options.line_of_sight_candidates = 1;
  const Camera& camera = options.camera;
  for (int y = options.window_px / 2; y < camera.height(); y += options.window_px) {
    for (int x = options.window_px / 2; x < camera.width(); x += options.window_px) {
      MapPoint p;
      p.point_in_world = 4.0 * Eigen::Vector3d((x - 0.5 - camera.cx()) / camera.fx(),
                                               (y - 0.5 - camera.cy()) / camera.fy(), 1.0);
      scene.map.points.push_back(p);
    }
  }
  const Rigid3d target = Pose(0, 0, 0, 0);
  int windows[2] = {0, 0}, from_beside[2] = {0, 0};
  for (int counted = 0; counted < 2; ++counted) {
    options.line_of_sight_view_points = counted == 1;
    const GeneratedView view = ViewSynthesizer(scene.map, scene.images, options).Generate(target);
    for (const WindowRecord& w : view.windows) {
      if (w.rule != FillRule::kHomography) continue;
      EXPECT_GT(w.plane_depth_m, 9.0);
      ++windows[counted];
      from_beside[counted] += w.source_keyframe == 0 ? 1 : 0;
    }
  }
  ASSERT_GT(windows[0], 200);
  EXPECT_EQ(windows[1], windows[0]);
  EXPECT_EQ(from_beside[0], windows[0]) << "the view's own points are not in the way";
  EXPECT_EQ(from_beside[1], 0) << "counted, they block the keyframe beside the view";
}

TEST(ViewSynthesizer, GroundPlaneFillsWindowsWithoutPoints) {
  // World z up: the textured plane z = kPlaneZ is the ground under cameras at z = 11.5 that
  // look down 60 degrees. The map has no points, so without the ground plane every window
  // falls to the rotation rule.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const double h = kPlaneZ + 1.5;
  auto down = [&](double x, double y) {
    return WorldFromCamFromHeading(Eigen::Vector3d(x, y, h), 0.0, DegToRad(-60));
  };
  PlaneMap scene = MakePlaneMap({{equirect, down(0, 0)}, {equirect, down(3, 1)}}, 0);
  SynthesisOptions options = SmallOptions();
  const Rigid3d target = down(1.5, 0.5);
  const cv::Mat actual = RenderScene(options.camera, target, true);
  const ViewSynthesizer without(scene.map, scene.images, options);
  const GeneratedView rotation = without.Generate(target);
  EXPECT_EQ(rotation.ground_windows, 0);
  EXPECT_TRUE(std::isnan(without.ground_z()));  // no provenance, no ground
  options.ground_fallback = true;
  options.ground_height_m = kPlaneZ;
  const ViewSynthesizer with(scene.map, scene.images, options);
  const GeneratedView ground = with.Generate(target);
  EXPECT_EQ(ground.ground_windows, static_cast<int>(ground.windows.size()));
  EXPECT_EQ(ground.empty_windows, 0);
  for (const WindowRecord& w : ground.windows) {
    EXPECT_TRUE(w.ground_plane);
    EXPECT_EQ(w.rule, FillRule::kHomography);
    EXPECT_NEAR(w.plane_distance_m, 1.5, 1e-9);
  }
  const double ssim_ground = Ssim(ground.image, actual);
  const double ssim_rotation = Ssim(rotation.image, actual);
  EXPECT_GT(ssim_ground, 0.8);
  EXPECT_GT(ssim_ground, ssim_rotation + 0.2);
  // A visual-odometry map records the camera height it assumed: ground = keyframes - 1.5 m.
  scene.map.provenance = {{"method", "visual_odometry"},
                          {"metric_scale", true},
                          {"options", {{"camera_height_m", 1.5}}}};
  EXPECT_NEAR(GroundHeightOfMap(scene.map), kPlaneZ, 1e-9);
}

TEST(ViewSynthesizer, PlanesStandOnTheGround) {
  // The ground of the previous test with sparse points on it. A window whose points lie on
  // the ground is mapped through the ground plane; a window straddling the edge of the points
  // keeps its fronto-parallel plane where that is nearer and takes the ground elsewhere.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const double h = kPlaneZ + 1.5;
  auto down = [&](double x, double y) {
    return WorldFromCamFromHeading(Eigen::Vector3d(x, y, h), 0.0, DegToRad(-60));
  };
  const PlaneMap scene = MakePlaneMap({{equirect, down(0, 0)}, {equirect, down(3, 1)}}, 40000);
  SynthesisOptions options = SmallOptions();
  options.ground_height_m = kPlaneZ;
  options.ground_under_planes = false;
  // The sources by direction, as this test was written: the nearest panorama (the default for
  // ground patches) stands 1.5 m above patches it sees 40-70 degrees off its axis, where the
  // 8-pixel grid interpolates the sampling position within 0.11 px, not 0.05
  // (GroundPatchesFromTheNearestKeyframe tests that choice).
  options.ground_source_nearest = false;
  const Rigid3d target = down(1.5, 0.5);
  const cv::Mat actual = RenderScene(options.camera, target, true);
  const GeneratedView planes = ViewSynthesizer(scene.map, scene.images, options).Generate(target);
  EXPECT_EQ(planes.plane_on_ground_windows, 0);
  options.ground_under_planes = true;
  const ViewSynthesizer synthesizer(scene.map, scene.images, options);
  const GeneratedView on_ground = synthesizer.Generate(target);
  int rule_windows = 0, ground_windows = 0;
  double max_pixel_error = 0;
  for (const WindowRecord& w : on_ground.windows) {
    if (w.point_count > 0 && w.ground_plane) ++ground_windows;
    if (w.rule != FillRule::kPlaneOnGround && !(w.point_count > 0 && w.ground_plane)) continue;
    rule_windows += w.rule == FillRule::kPlaneOnGround ? 1 : 0;
    // The records still tell where every pixel was sampled.
    const Camera& source = scene.map.keyframes[w.source_keyframe].camera;
    const std::vector<Eigen::Vector2d> engine =
        EngineSamplePositions(w, source, options.mapping_grid_px);
    for (int y = 0; y < w.rect.height; ++y) {
      for (int x = 0; x < w.rect.width; ++x) {
        const auto exact = SourcePixelOf(w, source, Eigen::Vector2d(w.rect.x + x, w.rect.y + y));
        ASSERT_TRUE(exact.has_value());
        Eigen::Vector2d e = engine[y * w.rect.width + x];
        e.x() -= source.width() * std::round((e.x() - exact->x()) / source.width());
        max_pixel_error = std::max(max_pixel_error, (e - *exact).norm());
      }
    }
  }
  EXPECT_EQ(rule_windows, on_ground.plane_on_ground_windows);
  EXPECT_GT(ground_windows, static_cast<int>(on_ground.windows.size()) / 3);
  EXPECT_LT(max_pixel_error, 0.05);
  const double ssim_planes = Ssim(planes.image, actual);
  const double ssim_on_ground = Ssim(on_ground.image, actual);
  EXPECT_GT(ssim_on_ground, ssim_planes + 0.02) << ssim_planes << " " << ssim_on_ground;
  std::printf("SSIM planes %.3f, on the ground %.3f; %d ground windows, %d plane-on-ground\n",
              ssim_planes, ssim_on_ground, ground_windows, rule_windows);
  EXPECT_EQ(FillRuleFromName("plane_on_ground"), FillRule::kPlaneOnGround);
}

TEST(ViewSynthesizer, GroundNoKeyframeSeesClearIsPastedFromNearby) {
  // The ground of PlanesStandOnTheGround, seen by two panoramas behind the new view, each
  // with a hedge of points (2 cm apart, x = 0.7 m, 0.05-0.7 m below the panoramas) in front
  // of it that every line of sight to the ground ahead crosses. The sparser hedge in front of
  // panorama 1 lets fewer points into each line.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const double h = kPlaneZ + 1.5;
  PlaneMap scene =
      MakePlaneMap({{equirect, WorldFromCamFromHeading(Eigen::Vector3d(0, 0, h), 0.0)},
                    {equirect, WorldFromCamFromHeading(Eigen::Vector3d(0, 1, h), 0.0)}},
                   40000);
  const std::size_t ground_points = scene.map.points.size();
  for (int side = 0; side < 2; ++side) {
    for (double x : side == 0 ? std::vector<double>{0.7, 0.75, 0.8} : std::vector<double>{0.7}) {
      for (double y = side == 0 ? -12.0 : 0.5; y < (side == 0 ? 0.5 : 13.0); y += 0.02) {
        for (double z = h - 0.7; z < h - 0.05; z += 0.02) {
          MapPoint p;
          p.point_in_world = Eigen::Vector3d(x, y, z);
          scene.map.points.push_back(p);
        }
      }
    }
  }
  SynthesisOptions options = SmallOptions();
  options.ground_height_m = kPlaneZ;
  options.neighbour_depth_min = 0;  // the ground rules themselves
  const Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(1.5, 0.5, h), 0.0, DegToRad(-40));
  auto generate = [&](bool nearby, bool fewest) {
    options.occluded_ground_nearby = nearby;
    options.line_of_sight_fewest = fewest;
    return ViewSynthesizer(scene.map, scene.images, options).Generate(target);
  };
  const GeneratedView blocked = generate(false, false);
  int checked = 0, from_first = 0;
  for (const WindowRecord& w : blocked.windows) {
    if (w.line_of_sight_points < 0) continue;
    ++checked;
    EXPECT_EQ(w.line_of_sight_points, 1)
        << "every line crosses a hedge: window " << w.rect.x << "," << w.rect.y;
    from_first += w.source_keyframe == 0 ? 1 : 0;
  }
  ASSERT_GT(checked, static_cast<int>(blocked.windows.size()) / 3);
  EXPECT_EQ(blocked.ground_nearby_windows, 0);
  // The least occluded keyframe: panorama 1, behind the sparser hedge, for the windows whose
  // first choice was panorama 0; the count of points in its line is recorded.
  const GeneratedView fewest = generate(false, true);
  int switched = 0;
  for (std::size_t i = 0; i < fewest.windows.size(); ++i) {
    const WindowRecord& w = fewest.windows[i];
    if (w.line_of_sight_points < 0) continue;
    EXPECT_GE(w.line_of_sight_points, 1);
    EXPECT_LE(w.line_of_sight_points, 64);
    if (blocked.windows[i].source_keyframe == 0 && w.source_keyframe == 1) ++switched;
  }
  EXPECT_GT(switched, from_first / 2) << "of " << from_first;
  // Pasted as the empty windows below the horizon: rotation only, the same keyframe for all.
  const GeneratedView nearby = generate(true, false);
  int pasted = 0, pasted_source = -1;
  for (const WindowRecord& w : nearby.windows) {
    if (w.rule != FillRule::kGroundNearby) continue;
    ++pasted;
    EXPECT_GT(w.point_count, 0);
    if (pasted_source < 0) pasted_source = w.source_keyframe;
    EXPECT_EQ(w.source_keyframe, pasted_source);
  }
  EXPECT_EQ(pasted, nearby.ground_nearby_windows);
  EXPECT_GT(pasted, checked / 2) << "of " << checked;
  EXPECT_EQ(FillRuleFromName("ground_nearby"), FillRule::kGroundNearby);
  // Without the hedges every line is clear and nothing is pasted.
  scene.map.points.resize(ground_points);
  const GeneratedView clear = generate(true, false);
  EXPECT_EQ(clear.ground_nearby_windows, 0);
  for (const WindowRecord& w : clear.windows) EXPECT_LE(w.line_of_sight_points, 0);
}

TEST(ViewSynthesizer, GroundPatchesFromTheNearestKeyframe) {
  // The ground of PlanesStandOnTheGround under a view looking 40 degrees down, seen by a
  // panorama 21.5 m behind the view on its axis (the same direction, the ground at a grazing
  // angle) and by one 2.5 m beside the patches. The angle rule (`--source angle`) takes the
  // one behind; with ground_source_nearest (the default) its ground patches come from the one
  // beside them, as every patch does by the nearest rule (the default).
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const double h = kPlaneZ + 1.5;
  const PlaneMap scene =
      MakePlaneMap({{equirect, WorldFromCamFromHeading(Eigen::Vector3d(-20, 0.5, h), 0.0)},
                    {equirect, WorldFromCamFromHeading(Eigen::Vector3d(3.3, 3.0, h), 0.0)}},
                   40000);
  SynthesisOptions options = SmallOptions();
  options.ground_height_m = kPlaneZ;
  options.source_choice = SourceChoice::kAngle;
  options.angle_source_reach = 0;  // which would also pass over the one behind
  const Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(1.5, 0.5, h), 0.0, DegToRad(-40));
  const cv::Mat actual = RenderScene(options.camera, target, true);
  int ground_patches[2] = {0, 0}, from_beside[2] = {0, 0};
  double ssim[2] = {0, 0};
  for (int nearest = 0; nearest < 2; ++nearest) {
    options.ground_source_nearest = nearest == 1;
    const GeneratedView view = ViewSynthesizer(scene.map, scene.images, options).Generate(target);
    for (const WindowRecord& w : view.windows) {
      if (!w.ground_plane || w.point_count == 0) continue;
      ++ground_patches[nearest];
      from_beside[nearest] += w.source_keyframe == 1 ? 1 : 0;
    }
    ssim[nearest] = Ssim(view.image, actual);
  }
  ASSERT_GT(ground_patches[0], static_cast<int>(actual.total() / 256 / 2));
  EXPECT_EQ(ground_patches[1], ground_patches[0]);
  EXPECT_LT(from_beside[0], ground_patches[0] / 10) << "the angle rule: from behind";
  EXPECT_GT(from_beside[1], ground_patches[1] * 9 / 10) << "nearest: from beside";
  EXPECT_GT(ssim[1], ssim[0]) << "the grazing view is the blurrier one";
  std::printf("ground patches %d: from beside %d (angle) / %d (nearest); SSIM %.3f / %.3f\n",
              ground_patches[0], from_beside[0], from_beside[1], ssim[0], ssim[1]);
}

TEST(ViewSynthesizer, PlaneOnGroundTakesTheNearerSurfacePerPixel) {
  // Points of a wall 8 m ahead of a camera 1.98 m above the ground, looking level: the windows
  // at the foot of the wall hold wall points above the line where wall and ground meet and
  // the ground below it. Every pixel of those windows must be sampled where the nearer of the
  // two surfaces along its ray projects into the source.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  // The wall's foot is then seen 56.5 px below the centre of the 320x240 view, in the middle of
  // a row of 32-pixel windows.
  const double h = kPlaneZ + 1.98;
  const Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(0, 0, h), 0.0, 0.0);
  const Rigid3d source_pose = WorldFromCamFromHeading(Eigen::Vector3d(-1.0, 0.7, h), 0.0, 0.0);
  PlaneMap scene = MakePlaneMap({{equirect, source_pose}}, 0);
  const Eigen::Vector3d forward = target.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = target.rotation * Eigen::Vector3d::UnitX();
  const double wall_m = 8.0;
  for (double a = -5; a <= 5; a += 0.1) {
    for (double b = 0.02; b <= 3; b += 0.1) {
      MapPoint p;
      p.point_in_world = target.translation + wall_m * forward + a * right +
                         (kPlaneZ + b - h) * Eigen::Vector3d::UnitZ();
      scene.map.points.push_back(p);
    }
  }
  SynthesisOptions options = SmallOptions();
  options.window_px = 32;
  options.ground_height_m = kPlaneZ;
  options.ground_under_planes = true;
  options.line_of_sight_candidates = 0;
  const GeneratedView view = ViewSynthesizer(scene.map, scene.images, options).Generate(target);
  const Eigen::Matrix3d K_inv = options.camera.K().inverse();
  int rule_windows = 0, ground_pixels = 0, wall_pixels = 0;
  double max_error = 0;
  for (const WindowRecord& w : view.windows) {
    if (w.rule != FillRule::kPlaneOnGround) continue;
    ++rule_windows;
    EXPECT_NEAR(w.plane_depth_m, wall_m, 0.01);
    for (int y = 0; y < w.rect.height; ++y) {
      for (int x = 0; x < w.rect.width; ++x) {
        const Eigen::Vector2d pixel(w.rect.x + x, w.rect.y + y);
        const Eigen::Vector3d ray = K_inv * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
        const Eigen::Vector3d ray_in_world = target.rotation * ray;
        double depth = wall_m;  // along the optical axis (ray.z() == 1)
        if (ray_in_world.z() < 0) {
          const double to_ground = (kPlaneZ - h) / ray_in_world.z();
          if (to_ground < depth) {
            depth = to_ground;
            ++ground_pixels;
          } else {
            ++wall_pixels;
          }
        } else {
          ++wall_pixels;
        }
        const Eigen::Vector3d point = target * (depth * ray);
        const auto expected = equirect.Project(source_pose.Inverse() * point);
        const auto sampled = SourcePixelOf(w, equirect, pixel);
        ASSERT_TRUE(expected && sampled);
        max_error = std::max(max_error, (*expected - *sampled).norm());
      }
    }
  }
  EXPECT_GT(rule_windows, 0);
  EXPECT_GT(ground_pixels, 0);
  EXPECT_GT(wall_pixels, 0);
  EXPECT_LT(max_error, 1e-3);
}

// Keyframes at `poses` with rendered panoramas of the test scene, appended to `map` and
// `images`.
void AddPanoramaKeyframes(const std::vector<Rigid3d>& poses, const Camera& camera, Map* map,
                          std::vector<cv::Mat>* images) {
  for (const Rigid3d& pose : poses) {
    Keyframe k;
    k.id = static_cast<int>(map->keyframes.size());
    k.camera = camera;
    k.world_from_cam = pose;
    map->keyframes.push_back(k);
    images->push_back(RenderScene(camera, pose, false));
  }
}

TEST(ViewSynthesizer, SkyAboveTheHorizonFromTheNearestPanorama) {
  // No map points. Keyframe 0 looks the same way as the new view but stands 30 m away;
  // keyframe 1 stands 2 m away, turned 90 degrees. Both are panoramas of a directional sky,
  // so a rotation-only copy from either is exact.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const Rigid3d far_same = WorldFromCamFromHeading(Eigen::Vector3d(-30, 0, 1.2), 0.0);
  const Rigid3d near_turned = WorldFromCamFromHeading(Eigen::Vector3d(0, 2, 1.2), kPi / 2);
  Map map;
  std::vector<cv::Mat> images;
  AddPanoramaKeyframes({far_same, near_turned}, equirect, &map, &images);
  const auto sources = std::make_shared<KeyframeImages>(images);
  const Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(0, 0, 1.2), 0.0);
  SynthesisOptions options = SmallOptions();
  const cv::Mat actual = RenderScene(options.camera, target, false);
  for (bool panorama : {true, false}) {
    options.sky_from_nearest_panorama = panorama;
    const GeneratedView view = ViewSynthesizer(map, sources, options).Generate(target);
    int above = 0;
    for (const WindowRecord& w : view.windows) {
      const bool is_above = w.rect.y + 0.5 * w.rect.height < options.camera.cy();
      above += is_above;
      EXPECT_EQ(w.rule, FillRule::kSkyRotation);
      EXPECT_EQ(w.source_keyframe, panorama && is_above ? 1 : 0) << panorama;
      EXPECT_GT(Psnr(view.image(w.rect), actual(w.rect)), 35.0);
    }
    EXPECT_EQ(above, 7 * 20);  // 16-pixel windows: rows 0-6 of 15 lie above the horizon
  }
}

// The scene of the sky-visibility tests: the new view 1.2 m above the origin, panorama 0
// 2 m to its side and panorama 1 30 m behind, both facing as it does; no map points yet.
struct SkyScene {
  SkyScene() {
    AddPanoramaKeyframes({near_pose, far_pose}, Camera::Equirectangular(1024, 512), &map, &images);
  }
  Rigid3d near_pose = WorldFromCamFromHeading(Eigen::Vector3d(0, 2, 1.2), 0.0);
  Rigid3d far_pose = WorldFromCamFromHeading(Eigen::Vector3d(-30, 0, 1.2), 0.0);
  Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(0, 0, 1.2), 0.0);
  Eigen::Vector3d forward = target.rotation * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(forward);
  SynthesisOptions options = SmallOptions();
  Map map;
  std::vector<cv::Mat> images;
};

// The windows of `view` above the horizon (centre above the principal point) that have no
// plane: those the sky rules fill.
std::vector<const WindowRecord*> SkyWindows(const GeneratedView& view, const Camera& camera) {
  std::vector<const WindowRecord*> sky;
  for (const WindowRecord& w : view.windows) {
    if (w.rect.y + 0.5 * w.rect.height < camera.cy() && w.rule != FillRule::kHomography) {
      sky.push_back(&w);
    }
  }
  return sky;
}

TEST(ViewSynthesizer, SkyFromThePanoramaThatSeesTheDirectionFree) {
  // The new view at the origin, no map point in its frustum. Panorama 0 stands 2 m to the
  // side with a cluster of map points 3 m in front of it, above the horizon; panorama 1
  // stands 30 m behind with a free view. With the visibility check, an empty window above
  // the horizon whose directions, seen from panorama 0, hold cluster points is copied from
  // panorama 1; every other one from panorama 0 (the nearest).
  SkyScene scene;
  const Rigid3d &near_pose = scene.near_pose, &target = scene.target;
  SynthesisOptions& options = scene.options;
  Map& map = scene.map;
  const Eigen::Vector3d &forward = scene.forward, &left = scene.left;
  // The window's own directions only (the column check, the default, is tested below).
  options.sky_visibility_column = false;
  // A 1 m x 1 m cluster 3 m ahead of panorama 0, 1-2 m above it (off the window borders).
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      MapPoint p;
      p.point_in_world = near_pose.translation + 3.0 * forward + (0.25 * i - 0.37) * left +
                         Eigen::Vector3d(0, 0, 1.03 + 0.25 * j);
      map.points.push_back(p);
    }
  }
  const auto sources = std::make_shared<KeyframeImages>(scene.images);
  const Rigid3d cam_from_world = target.Inverse();
  // Whether a world point lies in window `rect`'s directions seen from `apex`.
  auto in_window = [&](const Eigen::Vector3d& point, const Eigen::Vector3d& apex,
                       const cv::Rect& rect) {
    const Eigen::Vector3d d = cam_from_world.rotation * (point - apex);
    if (d.z() <= options.near_m) return false;
    const auto pixel = options.camera.Project(d);
    return pixel && pixel->x() >= rect.x - 0.5 && pixel->x() < rect.x + rect.width - 0.5 &&
           pixel->y() >= rect.y - 0.5 && pixel->y() < rect.y + rect.height - 0.5;
  };
  for (int candidates : {0, 4}) {
    options.sky_visibility_candidates = candidates;
    const GeneratedView view = ViewSynthesizer(map, sources, options).Generate(target);
    int switched = 0;
    for (const WindowRecord* window : SkyWindows(view, options.camera)) {
      const WindowRecord& w = *window;
      bool blocked = false;
      for (const MapPoint& p : map.points) {
        blocked |= in_window(p.point_in_world, near_pose.translation, w.rect);
        EXPECT_FALSE(in_window(p.point_in_world, target.translation, w.rect));
      }
      EXPECT_EQ(w.source_keyframe, candidates > 0 && blocked ? 1 : 0);
      switched += w.source_keyframe == 1;
    }
    EXPECT_EQ(switched > 0, candidates > 0);
  }
}

TEST(ViewSynthesizer, SkyColumnSkipsPanoramasThatSeeMapPointsAboveTheWindow) {
  // As above, but the map points are a roof line 2.4-2.6 m above panorama 0, 3 m in front of
  // it, and a tall building's top 40 m ahead to the right, above the new view's image. With
  // sky_visibility_column an empty window above the horizon is checked over its column up to
  // 80 degrees: from panorama 0 the roof line lies above some windows whose own directions
  // are free, which come from panorama 1 (30 m behind) instead.
  SkyScene scene;
  const Rigid3d &near_pose = scene.near_pose, &far_pose = scene.far_pose, &target = scene.target;
  SynthesisOptions& options = scene.options;
  Map& map = scene.map;
  const Eigen::Vector3d &forward = scene.forward, &left = scene.left;
  auto add_point = [&](const Eigen::Vector3d& point) {
    MapPoint p;
    p.point_in_world = point;
    map.points.push_back(p);
  };
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 2; ++j) {
      add_point(near_pose.translation + 3.0 * forward + (0.025 * i - 0.5) * left +
                Eigen::Vector3d(0, 0, 2.4 + 0.1 * j));
    }
    add_point(target.translation + 40.0 * forward - (8.0 + 0.1 * i) * left +
              Eigen::Vector3d(0, 0, 26.0));
  }
  const auto sources = std::make_shared<KeyframeImages>(scene.images);
  const Rigid3d cam_from_world = target.Inverse();
  const Camera& camera = options.camera;
  // Whether a map point lies in the directions of `rect`'s columns between pixel rows `top`
  // and `bottom` (the new view's orientation, seen from `apex`), grown by `grow` pixels.
  auto any_in = [&](const Eigen::Vector3d& apex, const cv::Rect& rect, double top, double bottom,
                    double grow) {
    for (const MapPoint& p : map.points) {
      const Eigen::Vector3d d = cam_from_world.rotation * (p.point_in_world - apex);
      if (d.z() <= options.near_m) continue;
      const double x = camera.fx() * d.x() / d.z() + camera.cx();
      const double y = camera.fy() * d.y() / d.z() + camera.cy();
      if (x >= rect.x - 0.5 - grow && x < rect.x + rect.width - 0.5 + grow && y >= top - grow &&
          y < bottom + grow) {
        return true;
      }
    }
    return false;
  };
  options.sky_visibility_candidates = 2;
  int switched = 0, checked = 0;
  for (const bool column : {false, true}) {
    options.sky_visibility_column = column;
    const GeneratedView view = ViewSynthesizer(map, sources, options).Generate(target);
    for (const WindowRecord* window : SkyWindows(view, camera)) {
      const WindowRecord& w = *window;
      const double sky = -1e9, top = w.rect.y - 0.5, bottom = w.rect.y + w.rect.height - 0.5;
      // Each decision with the directions shrunk and grown by a pixel: windows where they
      // differ are left out (a point on a border).
      bool decided[4][2];  // near column, far column, near window, far window
      for (int g = 0; g < 2; ++g) {
        const double grow = g == 0 ? -1.0 : 1.0;
        decided[0][g] = any_in(near_pose.translation, w.rect, sky, bottom, grow);
        decided[1][g] = any_in(far_pose.translation, w.rect, sky, bottom, grow);
        decided[2][g] = any_in(near_pose.translation, w.rect, top, bottom, grow);
        decided[3][g] = any_in(far_pose.translation, w.rect, top, bottom, grow);
      }
      bool ambiguous = false;
      for (const auto& d : decided) ambiguous |= d[0] != d[1];
      if (ambiguous) continue;
      const int by_window = decided[2][0] && !decided[3][0] ? 1 : 0;
      const int by_column = decided[0][0] && !decided[1][0] ? 1 : 0;
      EXPECT_EQ(w.source_keyframe, column ? by_column : by_window)
          << "window " << w.rect.x << "," << w.rect.y << (column ? " (column)" : "");
      if (column) {
        ++checked;
        switched += by_column != by_window;
      }
    }
  }
  EXPECT_GT(checked, 50);
  EXPECT_GT(switched, 0);
}

TEST(ViewSynthesizer, SkyFromAPanoramaThatSeesOverTheSurfaceBelow) {
  // A wall 30 m ahead of the new view, mapped only 6 m wide and up to 2.2 m high; panorama 0
  // stands 4 m before the wall and 5 m to its left, panorama 1 30 m behind the view. From
  // panorama 0 the empty windows' directions above the wall pass beside the mapped points,
  // so the check for map points takes it (the nearest); but its rays there run into the
  // wall's plane below the wall's top, where the view sees over the wall. With
  // sky_above_surface those windows come from panorama 1.
  Map map;
  std::vector<cv::Mat> images;
  const Rigid3d near_wall = WorldFromCamFromHeading(Eigen::Vector3d(26, 5, 1.2), 0.0);
  const Rigid3d behind = WorldFromCamFromHeading(Eigen::Vector3d(-30, 0, 1.2), 0.0);
  AddPanoramaKeyframes({near_wall, behind}, Camera::Equirectangular(1024, 512), &map, &images);
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 17; ++j) {
      MapPoint p;
      p.point_in_world = Eigen::Vector3d(30, -3 + 0.1 * i, 0.5 + 0.1 * j);
      map.points.push_back(p);
    }
  }
  const auto sources = std::make_shared<KeyframeImages>(images);
  const Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(0, 0, 1.2), 0.0);
  SynthesisOptions options = SmallOptions();
  options.sky_visibility_candidates = 2;
  const Camera& camera = options.camera;
  int below_top_from_near[2] = {0, 0}, over_the_wall = 0;
  for (const bool above_surface : {false, true}) {
    options.sky_above_surface = above_surface;
    const GeneratedView view = ViewSynthesizer(map, sources, options).Generate(target);
    for (const WindowRecord* window : SkyWindows(view, camera)) {
      const WindowRecord& w = *window;
      // The window's lowest ray from panorama 0, where it reaches the wall's plane (x = 30).
      const double u = w.rect.x + 0.5 * (w.rect.width - 1), v = w.rect.y + w.rect.height - 0.5;
      const Eigen::Vector3d ray =
          target.rotation *
          Eigen::Vector3d((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy(), 1);
      const Eigen::Vector3d at_wall = near_wall.translation + ray * (4.0 / ray.x());
      // Windows over the wall's mapped width whose ray from panorama 0 meets the plane
      // clearly below the wall's top (2.2 m; the view's estimate is its window's top edge).
      const bool over_wall = std::abs(std::atan2(ray.y(), ray.x())) < std::atan(2.5 / 30.0);
      if (!over_wall || at_wall.z() > 2.0) continue;
      over_the_wall += above_surface;
      below_top_from_near[above_surface] += w.source_keyframe == 0;
    }
  }
  EXPECT_GE(over_the_wall, 4);
  EXPECT_GE(below_top_from_near[0], 4);  // the check for map points alone takes panorama 0
  EXPECT_EQ(below_top_from_near[1], 0);
}

TEST(ViewSynthesizer, SkyLiftedAboveWhatTheOnlyPanoramaSees) {
  // As above, but panorama 0 is the only one: an empty window above the horizon whose
  // directions hold cluster points seen from it takes its directions turned upwards until
  // they pass over the cluster (rule sky_lifted); with the lift off it keeps the blocked view.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const Rigid3d near_pose = WorldFromCamFromHeading(Eigen::Vector3d(0, 2, 1.2), 0.0);
  const Rigid3d target = WorldFromCamFromHeading(Eigen::Vector3d(0, 0, 1.2), 0.0);
  SynthesisOptions options = SmallOptions();
  Map map;
  std::vector<cv::Mat> images;
  AddPanoramaKeyframes({near_pose}, equirect, &map, &images);
  const Eigen::Vector3d forward = target.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(forward);
  // A dense cluster (5 cm apart), so no window frustum slips between its points.
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      MapPoint p;
      p.point_in_world = near_pose.translation + 3.0 * forward + (0.05 * i - 0.37) * left +
                         Eigen::Vector3d(0, 0, 1.03 + 0.05 * j);
      map.points.push_back(p);
    }
  }
  const auto sources = std::make_shared<KeyframeImages>(images);
  for (double max_lift : {0.0, 45.0}) {
    options.sky_lift_max_deg = max_lift;
    const GeneratedView view = ViewSynthesizer(map, sources, options).Generate(target);
    int lifted = 0;
    for (const WindowRecord& w : view.windows) {
      if (w.rule != FillRule::kSkyLifted) continue;
      ++lifted;
      EXPECT_EQ(w.source_keyframe, 0);
      EXPECT_GT(w.sky_lift_deg, 0);
      EXPECT_LE(w.sky_lift_deg, max_lift);
      // The lifted directions from the panorama pass over the cluster: rays through the
      // window's corners and centre, as the record samples the panorama, do not pass through
      // the cluster (3 m ahead, 1 m wide, 1.03-2.03 m above the panorama; 6 cm margin).
      const cv::Rect& r = w.rect;
      for (const Eigen::Vector2d& pixel :
           {Eigen::Vector2d(r.x, r.y), Eigen::Vector2d(r.x + r.width - 1, r.y),
            Eigen::Vector2d(r.x, r.y + r.height - 1),
            Eigen::Vector2d(r.x + r.width - 1, r.y + r.height - 1),
            Eigen::Vector2d(r.x + 0.5 * r.width, r.y + 0.5 * r.height)}) {
        const auto source = SourcePixelOf(w, equirect, pixel);
        ASSERT_TRUE(source.has_value());
        const Eigen::Vector3d ray = near_pose.rotation * equirect.Unproject(*source);
        const double along = ray.dot(forward);
        if (along <= 0) continue;
        const Eigen::Vector3d hit = ray * (3.0 / along);
        const bool in_cluster =
            std::abs(hit.dot(left) - 0.13) < 0.44 && hit.z() > 1.09 && hit.z() < 1.97;
        EXPECT_FALSE(in_cluster) << "window " << r.x << "," << r.y;
      }
    }
    EXPECT_EQ(view.sky_lifted_windows, lifted);
    if (max_lift == 0) {
      EXPECT_EQ(lifted, 0);
    } else {
      EXPECT_GT(lifted, 0);
    }
  }
}

TEST(ViewSynthesizer, PixelsTheSourceDoesNotSeeComeFromAnotherKeyframe) {
  // Two narrow pinhole keyframes turned apart, each seeing about half of the new view; their
  // images overlap by a few pixels inside the window column 160-175, which neither sees
  // whole: its pixels come from both.
  const Camera narrow = Camera::PinholeFromHfov(400, 400, 60);
  const std::vector<std::pair<Camera, Rigid3d>> keyframes = {{narrow, Pose(0, 0, -1, -27.6)},
                                                             {narrow, Pose(0, 0, -1, 30.8)}};
  const PlaneMap scene = MakePlaneMap(keyframes, 40000);
  const Rigid3d target = Pose(0, 0, 0, 0);
  const Camera& camera = SmallOptions().camera;
  // The pixels some keyframe sees (the plane is exact, so the warp is exact).
  cv::Mat seen(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < camera.height(); ++v) {
    for (int u = 0; u < camera.width(); ++u) {
      const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(u, v));
      const Eigen::Vector3d point = ray * (kPlaneZ / ray.z());
      for (const auto& [kf_camera, pose] : keyframes) {
        const auto pixel = kf_camera.Project(pose.Inverse() * point);
        if (pixel && pixel->x() >= -0.5 && pixel->x() <= kf_camera.width() - 0.5 &&
            pixel->y() >= -0.5 && pixel->y() <= kf_camera.height() - 0.5) {
          seen.at<std::uint8_t>(v, u) = 255;
        }
      }
    }
  }
  const int unseen = camera.width() * camera.height() - cv::countNonZero(seen);
  SynthesisOptions one_source = SmallOptions();
  one_source.second_source_candidates = 0;
  const GeneratedView before =
      ViewSynthesizer(scene.map, scene.images, one_source).Generate(target);
  const GeneratedView after =
      ViewSynthesizer(scene.map, scene.images, SmallOptions()).Generate(target);
  EXPECT_GT(before.unfilled_pixels, unseen + 500);
  EXPECT_NEAR(after.unfilled_pixels, unseen, 20);
  int second = 0;
  for (const WindowRecord& w : after.windows) second += w.second_source_pixels;
  EXPECT_EQ(second, before.unfilled_pixels - after.unfilled_pixels);
  // The pixels filled by the second source show the plane as the direct render does.
  const cv::Mat actual = RenderScene(camera, target, true);
  cv::Mat differs;
  cv::cvtColor(cv::Mat(before.image != after.image), differs, cv::COLOR_BGR2GRAY);
  const cv::Mat changed = (differs > 0) & seen;
  ASSERT_GT(cv::countNonZero(changed), 500);
  EXPECT_GT(Psnr(after.image, actual, changed), 28.0);
  EXPECT_EQ(cv::countNonZero((after.labels != static_cast<int>(ObjectClass::kBuilding)) & changed),
            0);
}

TEST(ViewSynthesizer, RefusesNonFinitePoses) {
  const PlaneMap scene =
      MakePlaneMap({{Camera::PinholeFromHfov(160, 120, 90), Pose(0, 0, -1, 0)}}, 100);
  const ViewSynthesizer synthesizer(scene.map, scene.images, SmallOptions());
  Rigid3d bad = Pose(0, 0, 0, 0);
  bad.translation.x() = std::nan("");
  EXPECT_THROW(synthesizer.Generate(bad), InputError);
  SynthesisOptions options = SmallOptions();
  options.window_px = 0;
  EXPECT_THROW(ViewSynthesizer(scene.map, scene.images, options), OptionsError);
}

TEST(ViewQuality, MetricsBehave) {
  cv::Mat a(64, 64, CV_8UC3), b;
  cv::randu(a, 0, 255);
  EXPECT_TRUE(std::isinf(Psnr(a, a)));
  EXPECT_NEAR(Ssim(a, a), 1.0, 1e-6);
  b = a.clone();
  b(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar::all(0));
  EXPECT_LT(Ssim(a, b), 0.9);
  cv::Mat la(64, 64, CV_8UC1, cv::Scalar(1)), lb = la.clone();
  lb(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(3));
  EXPECT_NEAR(WindowLabelAgreement(la, lb, 32), 0.75, 1e-12);
  EXPECT_THROW(Psnr(a, la), InputError);
}

}  // namespace
}  // namespace viewseq
