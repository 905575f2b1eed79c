// The fast warp (float grid interpolation, cv::remap) against a slow reference written for
// this test: the warp before issue 20 (double bilinear grid interpolation, a bilinear sample
// per pixel in float, nearest labels). Sampling positions must agree within 0.05 px, images
// within 1 grey level of the reference sampled within 0.05 px of its position, labels exactly
// except at ties.
#include "engine/synthesis/window_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/object_class.h"
#include "engine/core/rng.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {
namespace {

// ---------------------------------------------------------------------------------------------
// The reference warp.

namespace reference {

bool ExactPosition(const WindowRecord& record, const Eigen::Matrix3d& ray_from_virtual_pixel,
                   const Camera& source, double x, double y, Eigen::Vector2d* pixel) {
  const Eigen::Vector3d q = HomographyAt(record, x, y) * Eigen::Vector3d(x, y, 1.0);
  const auto p = source.Project(ray_from_virtual_pixel * q);
  if (!p) return false;
  *pixel = *p;
  return true;
}

// Positions in double; NaN where the source cannot see the ray.
std::vector<Eigen::Vector2d> Positions(const WindowRecord& record, const Camera& source,
                                       int grid_px) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const cv::Rect& r = record.rect;
  std::vector<Eigen::Vector2d> positions(r.area(), Eigen::Vector2d(nan, nan));
  if (record.source_keyframe < 0 || record.rule == FillRule::kUnfilled) return positions;
  if (source.model() == CameraModel::kPinhole && !source.HasDistortion()) {
    for (int y = 0; y < r.height; ++y) {
      for (int x = 0; x < r.width; ++x) {
        const Eigen::Vector3d q =
            HomographyAt(record, r.x + x, r.y + y) * Eigen::Vector3d(r.x + x, r.y + y, 1.0);
        if (q.z() > 1e-12) positions[y * r.width + x] = q.hnormalized();
      }
    }
    return positions;
  }
  const Eigen::Matrix3d ray = record.source_from_virtual * record.virtual_K.inverse();
  const bool equirect = source.model() == CameraModel::kEquirectangular;
  auto nodes = [grid_px](int size) {
    std::vector<int> n;
    for (int v = 0; v < size - 1; v += grid_px) n.push_back(v);
    n.push_back(size - 1);
    return n;
  };
  const std::vector<int> nx = nodes(r.width), ny = nodes(r.height);
  std::vector<Eigen::Vector2d> grid(nx.size() * ny.size());
  std::vector<int> kind(grid.size(), 0);
  double reference_u = nan;
  for (std::size_t j = 0; j < ny.size(); ++j) {
    for (std::size_t i = 0; i < nx.size(); ++i) {
      Eigen::Vector2d p;
      if (!ExactPosition(record, ray, source, r.x + nx[i], r.y + ny[j], &p)) continue;
      if (equirect) {
        if (std::isnan(reference_u)) reference_u = p.x();
        while (p.x() - reference_u > 0.5 * source.width()) p.x() -= source.width();
        while (p.x() - reference_u < -0.5 * source.width()) p.x() += source.width();
      }
      grid[j * nx.size() + i] = p;
      kind[j * nx.size() + i] =
          &HomographyAt(record, r.x + nx[i], r.y + ny[j]) == &record.ground_homography ? 2 : 1;
    }
  }
  for (int y = 0; y < r.height; ++y) {
    // The cell of a pixel: the last one whose node range holds it.
    std::size_t j = 0;
    while (j + 2 < ny.size() && y >= ny[j + 1]) ++j;
    const std::size_t j1 = std::min(j + 1, ny.size() - 1);
    const double ty = ny[j1] > ny[j] ? double(y - ny[j]) / (ny[j1] - ny[j]) : 0.0;
    for (int x = 0; x < r.width; ++x) {
      std::size_t i = 0;
      while (i + 2 < nx.size() && x >= nx[i + 1]) ++i;
      const std::size_t i1 = std::min(i + 1, nx.size() - 1);
      const double tx = nx[i1] > nx[i] ? double(x - nx[i]) / (nx[i1] - nx[i]) : 0.0;
      const std::size_t a = j * nx.size() + i, b = j * nx.size() + i1, c = j1 * nx.size() + i,
                        d = j1 * nx.size() + i1;
      Eigen::Vector2d& out = positions[y * r.width + x];
      if (kind[a] && kind[a] == kind[b] && kind[a] == kind[c] && kind[a] == kind[d]) {
        out = (1 - ty) * ((1 - tx) * grid[a] + tx * grid[b]) +
              ty * ((1 - tx) * grid[c] + tx * grid[d]);
      } else {
        Eigen::Vector2d p;
        if (ExactPosition(record, ray, source, r.x + x, r.y + y, &p)) out = p;
      }
    }
  }
  return positions;
}

bool Inside(const Eigen::Vector2d& p, const Camera& source) {
  const double w = source.width(), h = source.height();
  if (std::isnan(p.x()) || !(p.y() >= -0.5 && p.y() <= h - 0.5)) return false;
  return source.model() == CameraModel::kEquirectangular || (p.x() >= -0.5 && p.x() <= w - 0.5);
}

// Distance of p to the edge of the region where Inside holds (0 for NaN).
double BorderDistance(const Eigen::Vector2d& p, const Camera& source) {
  if (std::isnan(p.x())) return 0;
  double d = std::min(std::abs(p.y() + 0.5), std::abs(p.y() - (source.height() - 0.5)));
  if (source.model() != CameraModel::kEquirectangular) {
    d = std::min({d, std::abs(p.x() + 0.5), std::abs(p.x() - (source.width() - 0.5))});
  }
  return d;
}

// Bilinear sample of channel c at (u, v), u wrapping around for equirectangular sources.
double Sample(const cv::Mat& image, bool equirect, double u, double v, int c) {
  const int w = image.cols, h = image.rows;
  if (equirect) u = u - w * std::floor(u / w);
  const double fu = std::floor(u), fv = std::floor(v);
  const double ax = u - fu, ay = v - fv;
  auto at = [&](int x, int y) {
    x = equirect ? ((x % w) + w) % w : std::clamp(x, 0, w - 1);
    y = std::clamp(y, 0, h - 1);
    return static_cast<double>(image.ptr<cv::Vec3b>(y)[x][c]);
  };
  const int x0 = static_cast<int>(fu), y0 = static_cast<int>(fv);
  return (1 - ax) * (1 - ay) * at(x0, y0) + ax * (1 - ay) * at(x0 + 1, y0) +
         (1 - ax) * ay * at(x0, y0 + 1) + ax * ay * at(x0 + 1, y0 + 1);
}

std::uint8_t NearestLabel(const cv::Mat& labels, bool equirect, double u, double v) {
  const int w = labels.cols, h = labels.rows;
  if (equirect) u = u - w * std::floor(u / w);
  int x = static_cast<int>(std::floor(u)) + (u - std::floor(u) < 0.5 ? 0 : 1);
  int y = static_cast<int>(std::floor(v)) + (v - std::floor(v) < 0.5 ? 0 : 1);
  x = equirect ? x % w : std::clamp(x, 0, w - 1);
  y = std::clamp(y, 0, h - 1);
  return labels.ptr<std::uint8_t>(y)[x];
}

// p - 0.05, p + 0.05 and the pixel line between them, if any.
std::vector<double> Candidates(double p) {
  std::vector<double> c = {p - 0.05, p + 0.05};
  if (std::floor(p + 0.05) > p - 0.05) c.push_back(std::floor(p + 0.05));
  return c;
}

// Whether every channel of `value` lies within 1 grey level of the bilinear samples within
// 0.05 px of p (v clamped to the image as the warp does).
bool SampledNear(const cv::Mat& image, bool equirect, const Eigen::Vector2d& p,
                 const cv::Vec3b& value) {
  for (int c = 0; c < 3; ++c) {
    // Bilinear interpolation is linear along u and v between pixel centres: its extremes over
    // the square of +-0.05 px lie at the corners of the square's parts between the pixel
    // lines crossing it.
    double lo = 1e9, hi = -1e9;
    for (const double u : Candidates(p.x())) {
      for (const double v : Candidates(p.y())) {
        const double s = Sample(image, equirect, u, std::clamp(v, -0.5, image.rows - 0.5), c);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    }
    if (value[c] < lo - 1.0 || value[c] > hi + 1.0) return false;
  }
  return true;
}

// Fraction distance to a label tie (x.5) in u or v.
double TieDistance(const Eigen::Vector2d& p) {
  auto d = [](double t) { return std::abs(t - std::floor(t) - 0.5); };
  return std::min(d(p.x()), d(p.y()));
}

}  // namespace reference

// ---------------------------------------------------------------------------------------------
// Comparison of one view (records + images) with the reference warp.

struct Sources {
  std::vector<Camera> cameras;
  std::vector<cv::Mat> images, labels;
};

struct Differences {
  double max_position_error = 0;
  int compared_pixels = 0;
  int image_outside_tolerance = 0;
  int unfilled_mismatch = 0;  // filled state differs away from the border of the source
  int label_mismatch = 0;     // away from ties
  int fast_unfilled = 0, reference_unfilled = 0;
};

void Compare(const std::vector<WindowRecord>& windows, const Sources& sources, int grid_px,
             int unfilled_gray, const cv::Mat& image, const cv::Mat& labels, Differences* diff) {
  for (const WindowRecord& record : windows) {
    if (record.source_keyframe < 0) continue;
    const Camera& source = sources.cameras[record.source_keyframe];
    const cv::Mat& src = sources.images[record.source_keyframe];
    const bool equirect = source.model() == CameraModel::kEquirectangular;
    const std::vector<Eigen::Vector2d> ref = reference::Positions(record, source, grid_px);
    const std::vector<Eigen::Vector2d> fast = EngineSamplePositions(record, source, grid_px);
    ASSERT_EQ(ref.size(), fast.size());
    const cv::Rect& r = record.rect;
    for (int y = 0; y < r.height; ++y) {
      for (int x = 0; x < r.width; ++x) {
        const Eigen::Vector2d& p = ref[y * r.width + x];
        const Eigen::Vector2d& q = fast[y * r.width + x];
        ASSERT_EQ(std::isnan(p.x()), std::isnan(q.x()));
        const bool inside = reference::Inside(p, source);
        diff->reference_unfilled += inside ? 0 : 1;
        const cv::Vec3b value = image.ptr<cv::Vec3b>(r.y + y)[r.x + x];
        const bool fast_unfilled =
            value == cv::Vec3b::all(static_cast<std::uint8_t>(unfilled_gray)) &&
            !reference::Inside(q, source);
        diff->fast_unfilled += fast_unfilled ? 1 : 0;
        if (std::isnan(p.x())) continue;
        Eigen::Vector2d e = q - p;
        if (equirect) e.x() -= source.width() * std::round(e.x() / source.width());
        // Positions far outside the source (float: 1e-7 relative) only decide "unfilled".
        if (inside) diff->max_position_error = std::max(diff->max_position_error, e.norm());
        if (inside != reference::Inside(q, source)) {
          if (reference::BorderDistance(p, source) > 1e-3) ++diff->unfilled_mismatch;
          continue;
        }
        if (!inside) {
          if (value != cv::Vec3b::all(static_cast<std::uint8_t>(unfilled_gray))) {
            ++diff->unfilled_mismatch;
          }
          if (!labels.empty() && labels.ptr<std::uint8_t>(r.y + y)[r.x + x] !=
                                     static_cast<std::uint8_t>(ObjectClass::kVoid)) {
            ++diff->label_mismatch;
          }
          continue;
        }
        ++diff->compared_pixels;
        if (!reference::SampledNear(src, equirect, p, value)) ++diff->image_outside_tolerance;
        if (!labels.empty() && reference::TieDistance(p) > 1e-3) {
          const std::uint8_t expected = reference::NearestLabel(
              sources.labels[record.source_keyframe], equirect, p.x(), p.y());
          if (labels.ptr<std::uint8_t>(r.y + y)[r.x + x] != expected) ++diff->label_mismatch;
        }
      }
    }
  }
}

void ExpectSame(const Differences& d, const char* what) {
  EXPECT_LT(d.max_position_error, 0.05) << what;
  EXPECT_EQ(d.image_outside_tolerance, 0) << what;
  EXPECT_EQ(d.unfilled_mismatch, 0) << what;
  EXPECT_EQ(d.label_mismatch, 0) << what;
  EXPECT_NEAR(d.fast_unfilled, d.reference_unfilled, 2) << what;
}

// A textured source image (smooth pattern plus noise, so that 0.05 px matters) and labels in
// blocks of classes.
void MakeSource(const Camera& camera, int seed, cv::Mat* image, cv::Mat* labels) {
  *image = cv::Mat(camera.height(), camera.width(), CV_8UC3);
  *labels = cv::Mat(camera.height(), camera.width(), CV_8UC1);
  Rng rng = MakeRng(DefaultSeed(), seed);
  std::uniform_int_distribution<int> noise(-40, 40);
  for (int y = 0; y < camera.height(); ++y) {
    for (int x = 0; x < camera.width(); ++x) {
      for (int c = 0; c < 3; ++c) {
        const double v = 128 + 70 * std::sin(0.11 * x + 0.7 * c) * std::cos(0.083 * y - c);
        image->ptr<cv::Vec3b>(y)[x][c] = cv::saturate_cast<std::uint8_t>(v + noise(rng));
      }
      labels->ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(
          kObjectClasses[((x / 7) + 3 * (y / 5)) % kObjectClasses.size()]);
    }
  }
}

Rigid3d Pose(double x, double y, double z, double yaw_deg, double pitch_deg = 0) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(DegToRad(yaw_deg), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(DegToRad(pitch_deg), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return Rigid3d(R, Eigen::Vector3d(x, y, z));
}

struct Scene {
  Map map;
  Sources sources;
  std::shared_ptr<KeyframeImages> images;
};

// Points on the plane z = 10 (|x|, |y| < 12) and keyframes with textured images.
Scene MakeScene(const std::vector<std::pair<Camera, Rigid3d>>& keyframes) {
  Scene scene;
  Rng rng = MakeRng(DefaultSeed(), 33);
  std::uniform_real_distribution<double> coord(-12, 12);
  for (int i = 0; i < 20000; ++i) {
    MapPoint p;
    p.point_in_world = Eigen::Vector3d(coord(rng), coord(rng), 10.0);
    scene.map.points.push_back(p);
  }
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    Keyframe keyframe;
    keyframe.id = static_cast<int>(k);
    keyframe.camera = keyframes[k].first;
    keyframe.world_from_cam = keyframes[k].second;
    scene.map.keyframes.push_back(keyframe);
    cv::Mat image, labels;
    MakeSource(keyframe.camera, static_cast<int>(k) + 1, &image, &labels);
    scene.sources.cameras.push_back(keyframe.camera);
    scene.sources.images.push_back(image);
    scene.sources.labels.push_back(labels);
  }
  scene.map.bucket_size_m = 1.0;
  scene.images = std::make_shared<KeyframeImages>(scene.sources.images, scene.sources.labels);
  return scene;
}

SynthesisOptions ViewOptions() {
  SynthesisOptions options;
  options.camera = Camera::PinholeFromHfov(320, 240, 100);
  options.unfilled_gray = 77;
  // The comparison is of each window's own source: no pixels from second sources.
  options.second_source_candidates = 0;
  return options;
}

TEST(WindowSampling, FastWarpMatchesTheReferenceForEveryKindOfSource) {
  const std::vector<std::pair<Camera, const char*>> cameras = {
      {Camera::Equirectangular(1024, 512), "equirectangular"},
      {Camera::PinholeFromHfov(480, 360, 80), "pinhole"},
      {Camera::PinholeFromHfov(480, 360, 80).WithDistortion(-0.08, 0.01, 0.001, -0.0005),
       "distorted pinhole"}};
  for (const auto& [camera, name] : cameras) {
    // Two keyframes; the view turns so that a pinhole source leaves part of it unfilled and
    // the equirectangular one is read across its seam (yaw 180).
    const Scene scene =
        MakeScene({{camera, Pose(1.0, -0.4, -3.0, 8, 3)}, {camera, Pose(-2.0, 0.5, -1.0, -20)}});
    const SynthesisOptions options = ViewOptions();
    const ViewSynthesizer synthesizer(scene.map, scene.images, options);
    int compared = 0;
    for (const Rigid3d& target :
         {Pose(0.2, 0.1, 0.5, -5), Pose(0.5, 0, 0, 35, -10), Pose(0, 0, 0, 180)}) {
      const GeneratedView view = synthesizer.Generate(target);
      Differences d;
      Compare(view.windows, scene.sources, options.mapping_grid_px, options.unfilled_gray,
              view.image, view.labels, &d);
      ExpectSame(d, name);
      EXPECT_EQ(view.unfilled_pixels, d.fast_unfilled) << name;
      compared += d.compared_pixels;
    }
    // The scaling baseline shares the sampler.
    ScalingOptions scaling_options;
    scaling_options.camera = options.camera;
    const ScalingSynthesizer scaling(scene.map, scene.images, scaling_options);
    const GeneratedView scaled = scaling.Generate(Pose(0.3, 0, 2.0, 12));
    Differences d;
    Compare(scaled.windows, scene.sources, scaling_options.mapping_grid_px, 0, scaled.image,
            scaled.labels, &d);
    ExpectSame(d, name);
    EXPECT_GT(compared + d.compared_pixels, 50000) << name;
  }
}

TEST(WindowSampling, FastWarpMatchesTheReferenceNearThePoles) {
  // Views looking steeply up and down: the panorama's longitude changes fast inside the
  // windows near its poles, where grid nodes are projected exactly instead of from small angles.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const Scene scene =
      MakeScene({{equirect, Pose(1.0, -0.4, -3.0, 8, 3)}, {equirect, Pose(-2.0, 0.5, -1.0, -20)}});
  const SynthesisOptions options = ViewOptions();
  const ViewSynthesizer synthesizer(scene.map, scene.images, options);
  for (const Rigid3d& target :
       {Pose(0, 0, 0, 30, 80), Pose(0, 0, 0, -60, -85), Pose(0.3, 0, 1, 100, 60)}) {
    const GeneratedView view = synthesizer.Generate(target);
    Differences d;
    Compare(view.windows, scene.sources, options.mapping_grid_px, options.unfilled_gray, view.image,
            view.labels, &d);
    ExpectSame(d, "near the poles");
    EXPECT_GT(d.compared_pixels, 70000);
  }
}

TEST(WindowSampling, MaskedWarpSamplesOnlyTheWantedPixelsTheSourceSees) {
  // The second sources' sampler (ViewWarper::WarpMasked) against the reference: the wanted
  // pixels the source sees are filled as the reference samples them and cleared, all others
  // stay; OutsidePixels are the pixels the source does not see.
  for (const Camera& camera :
       {Camera::Equirectangular(1024, 512), Camera::PinholeFromHfov(480, 360, 80)}) {
    const Scene scene = MakeScene({{camera, Pose(1.0, -0.4, -3.0, 8, 3)}});
    const SynthesisOptions options = ViewOptions();
    const ViewSynthesizer synthesizer(scene.map, scene.images, options);
    const GeneratedView view = synthesizer.Generate(Pose(0.5, 0, 0, 35, -10));
    constexpr std::uint8_t kUntouched = 250;
    cv::Mat image(view.image.size(), CV_8UC3, cv::Scalar::all(kUntouched));
    cv::Mat labels(view.image.size(), CV_8UC1, cv::Scalar(kUntouched));
    synthesis_detail::ViewWarper warper(options.unfilled_gray, &image, &labels);
    const bool equirect = camera.model() == CameraModel::kEquirectangular;
    int filled_pixels = 0, kept_pixels = 0, outside_total = 0;
    for (const WindowRecord& record : view.windows) {
      if (record.source_keyframe < 0) continue;
      const cv::Rect& r = record.rect;
      std::vector<char> outside;
      outside_total += warper.OutsidePixels(record, camera, options.mapping_grid_px,
                                            scene.sources.images[0], &outside);
      std::vector<char> wanted(r.area());
      for (int i = 0; i < r.area(); ++i) wanted[i] = i % 3 != 1 ? 1 : 0;
      const std::vector<char> wanted_before = wanted;
      const int filled =
          warper.WarpMasked(record, camera, options.mapping_grid_px, scene.sources.images[0],
                            scene.sources.labels[0], &wanted);
      const std::vector<Eigen::Vector2d> ref =
          reference::Positions(record, camera, options.mapping_grid_px);
      int cleared = 0;
      for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x) {
          const int i = y * r.width + x;
          const Eigen::Vector2d& p = ref[i];
          const cv::Vec3b value = image.ptr<cv::Vec3b>(r.y + y)[r.x + x];
          const std::uint8_t label = labels.ptr<std::uint8_t>(r.y + y)[r.x + x];
          cleared += wanted_before[i] && !wanted[i] ? 1 : 0;
          const bool inside = reference::Inside(p, camera);
          if (reference::BorderDistance(p, camera) > 1e-3) {
            ASSERT_EQ(outside[i] != 0, !inside) << "pixel " << x << ", " << y;
          }
          if (wanted_before[i] && !wanted[i]) {
            ASSERT_EQ(outside[i], 0);
            ASSERT_TRUE(reference::SampledNear(scene.sources.images[0], equirect, p, value));
            if (reference::TieDistance(p) > 1e-3) {
              ASSERT_EQ(label,
                        reference::NearestLabel(scene.sources.labels[0], equirect, p.x(), p.y()));
            }
            ++filled_pixels;
          } else {
            ASSERT_TRUE(!wanted_before[i] || outside[i]);
            ASSERT_EQ(value, cv::Vec3b::all(kUntouched));
            ASSERT_EQ(label, kUntouched);
            ++kept_pixels;
          }
        }
      }
      EXPECT_EQ(filled, cleared);
    }
    EXPECT_EQ(outside_total, view.unfilled_pixels);
    EXPECT_GT(filled_pixels, 20000);
    EXPECT_GT(kept_pixels, 20000);
    if (!equirect) {
      EXPECT_GT(outside_total, 1000);
    }
  }
}

TEST(WindowSampling, PlaneOnGroundCellsAreComputedPerPixel) {
  // Records of rule kPlaneOnGround whose two homographies differ by a shift: the line where
  // the ground becomes nearer crosses the windows, and the cells it crosses are exact.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const Scene scene = MakeScene({{equirect, Pose(1.0, -0.4, -3.0, 8, 3)}});
  SynthesisOptions options = ViewOptions();
  options.window_px = 32;
  const ViewSynthesizer synthesizer(scene.map, scene.images, options);
  GeneratedView view = synthesizer.Generate(Pose(0.2, 0.1, 0.5, -5));
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = 9.3;
  shift(1, 2) = -4.1;
  for (WindowRecord& w : view.windows) {
    w.rule = FillRule::kPlaneOnGround;
    w.ground_homography = w.homography * shift;
    // Ground nearer below the slanted line y = 120 + 0.4 (x - 160).
    w.plane_inverse_depth = Eigen::Vector3d(0, 0, 1);
    w.ground_inverse_depth = Eigen::Vector3d(-0.4 / 120, 1.0 / 120, -(64.0 - 0.4 * 160) / 120);
  }
  cv::Mat image(view.image.size(), CV_8UC3, cv::Scalar::all(0));
  cv::Mat labels(view.image.size(), CV_8UC1, cv::Scalar(0));
  synthesis_detail::ViewWarper warper(options.unfilled_gray, &image, &labels);
  int split_windows = 0;
  for (const WindowRecord& w : view.windows) {
    const int unfilled = warper.Warp(w, equirect, options.mapping_grid_px, scene.sources.images[0],
                                     scene.sources.labels[0]);
    EXPECT_EQ(unfilled, 0);
    const bool top = &HomographyAt(w, w.rect.x, w.rect.y) == &w.ground_homography;
    const bool bottom = &HomographyAt(w, w.rect.x, w.rect.br().y - 1) == &w.ground_homography;
    split_windows += top != bottom ? 1 : 0;
  }
  warper.Flush();
  EXPECT_GT(split_windows, 5);
  Differences d;
  Compare(view.windows, scene.sources, options.mapping_grid_px, options.unfilled_gray, image,
          labels, &d);
  ExpectSame(d, "plane on ground");
  EXPECT_GT(d.compared_pixels, 50000);
}

TEST(WindowSampling, DegenerateWindows) {
  // Windows of one pixel, one row and one column, and a window the source cannot see.
  const Camera equirect = Camera::Equirectangular(1024, 512);
  const Scene scene = MakeScene({{equirect, Pose(0, 0, 0, 0)}});
  cv::Mat image(64, 64, CV_8UC3, cv::Scalar::all(0)), labels(64, 64, CV_8UC1, cv::Scalar(0));
  std::vector<WindowRecord> windows;
  for (const cv::Rect& rect : {cv::Rect(0, 0, 1, 1), cv::Rect(1, 0, 40, 1), cv::Rect(0, 1, 1, 40),
                               cv::Rect(5, 5, 9, 17)}) {
    WindowRecord w;
    w.rect = rect;
    w.source_keyframe = 0;
    w.rule = FillRule::kSkyRotation;
    synthesis_detail::VirtualViewOf(equirect, Eigen::Vector3d(0.3, 0.1, 1), &w.source_from_virtual,
                                    &w.virtual_K);
    w.homography = w.virtual_K * Camera::PinholeFromHfov(64, 64, 60).K().inverse();
    windows.push_back(w);
  }
  WindowRecord unfilled;
  unfilled.rect = cv::Rect(20, 20, 10, 10);
  windows.push_back(unfilled);
  synthesis_detail::ViewWarper warper(5, &image, &labels);
  for (const WindowRecord& w : windows) {
    const int n = warper.Warp(w, equirect, 8, scene.sources.images[0], scene.sources.labels[0]);
    EXPECT_EQ(n, w.source_keyframe < 0 ? w.rect.area() : 0);
  }
  warper.Flush();
  Differences d;
  Compare(windows, scene.sources, 8, 5, image, labels, &d);
  EXPECT_LT(d.max_position_error, 0.05);
  EXPECT_EQ(d.image_outside_tolerance, 0);
  EXPECT_EQ(d.label_mismatch, 0);
  EXPECT_EQ(cv::countNonZero(labels(unfilled.rect) != static_cast<int>(ObjectClass::kVoid)), 0);
}

}  // namespace
}  // namespace viewseq
