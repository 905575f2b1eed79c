#include "engine/synthesis/view_synthesizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <Eigen/Eigenvalues>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/synthesis/second_source.h"
#include "engine/synthesis/window_front.h"
#include "engine/synthesis/window_sampling.h"

namespace viewseq {

using synthesis_detail::ComputeSamplePositions;
using synthesis_detail::FillFromOtherSources;
using synthesis_detail::ViewWarper;
using synthesis_detail::VirtualViewOf;
using synthesis_detail::WindowGrid;

const char* FillRuleName(FillRule rule) {
  switch (rule) {
    case FillRule::kHomography:
      return "homography";
    case FillRule::kSkyRotation:
      return "sky_rotation";
    case FillRule::kSkyRotationBeyond5Deg:
      return "sky_rotation_beyond_limit";
    case FillRule::kUnfilled:
      return "unfilled";
    case FillRule::kScaling:
      return "scaling";
    case FillRule::kNeighbourDepth:
      return "neighbour_depth";
    case FillRule::kPlaneOnGround:
      return "plane_on_ground";
    case FillRule::kSkyLifted:
      return "sky_lifted";
    case FillRule::kGroundNearby:
      return "ground_nearby";
  }
  return "unfilled";
}

const Eigen::Matrix3d& HomographyAt(const WindowRecord& record, double x, double y) {
  if (record.rule != FillRule::kPlaneOnGround) return record.homography;
  const Eigen::Vector3d pixel(x, y, 1.0);
  return record.ground_inverse_depth.dot(pixel) > record.plane_inverse_depth.dot(pixel)
             ? record.ground_homography
             : record.homography;
}

FillRule FillRuleFromName(const std::string& name) {
  for (FillRule rule : kAllFillRules) {
    if (name == FillRuleName(rule)) return rule;
  }
  throw InputError("unknown fill rule '" + name + "'");
}

// ---------------------------------------------------------------------------------------------
// Source images

struct KeyframeImages::Impl {
  struct Slot {
    std::once_flag once;
    cv::Mat image;
    cv::Mat labels;
  };
  std::vector<std::filesystem::path> image_paths;
  std::vector<std::filesystem::path> label_paths;
  std::vector<std::unique_ptr<Slot>> slots;
  bool has_labels = false;

  void Load(int i) const {
    Slot& slot = *slots[i];
    std::call_once(slot.once, [&] {
      if (i < static_cast<int>(image_paths.size())) {
        cv::Mat image = cv::imread(image_paths[i].string(), cv::IMREAD_COLOR);
        if (image.empty()) {
          throw IoError("cannot read keyframe image '" + image_paths[i].string() + "'");
        }
        cv::Mat labels;
        if (i < static_cast<int>(label_paths.size()) && !label_paths[i].empty()) {
          labels = cv::imread(label_paths[i].string(), cv::IMREAD_UNCHANGED);
          if (labels.empty()) {
            throw IoError("cannot read keyframe label image '" + label_paths[i].string() + "'");
          }
          if (labels.channels() > 1) cv::extractChannel(labels, labels, 0);
          if (labels.depth() != CV_8U) labels.convertTo(labels, CV_8U);
        }
        slot.image = image;
        slot.labels = labels;
      }
    });
  }
};

KeyframeImages::KeyframeImages(std::vector<std::filesystem::path> image_paths,
                               std::vector<std::filesystem::path> label_paths)
    : impl_(std::make_unique<Impl>()) {
  impl_->image_paths = std::move(image_paths);
  impl_->label_paths = std::move(label_paths);
  impl_->has_labels = !impl_->label_paths.empty();
  for (const auto& p : impl_->label_paths) impl_->has_labels &= !p.empty();
  for (std::size_t i = 0; i < impl_->image_paths.size(); ++i) {
    impl_->slots.push_back(std::make_unique<Impl::Slot>());
  }
}

KeyframeImages::KeyframeImages(std::vector<cv::Mat> images, std::vector<cv::Mat> labels)
    : impl_(std::make_unique<Impl>()) {
  impl_->has_labels = !labels.empty() && labels.size() == images.size();
  for (std::size_t i = 0; i < images.size(); ++i) {
    auto slot = std::make_unique<Impl::Slot>();
    if (images[i].type() == CV_8UC1) {
      cv::cvtColor(images[i], slot->image, cv::COLOR_GRAY2BGR);
    } else if (images[i].type() == CV_8UC3) {
      slot->image = images[i];
    } else {
      throw InputError("keyframe image " + std::to_string(i) + " must be CV_8UC3 or CV_8UC1");
    }
    if (impl_->has_labels) {
      if (labels[i].type() != CV_8UC1 || labels[i].size() != images[i].size()) {
        throw InputError("keyframe label image " + std::to_string(i) +
                         " must be CV_8UC1 of the image's size");
      }
      slot->labels = labels[i];
    }
    std::call_once(slot->once, [] {});
    impl_->slots.push_back(std::move(slot));
  }
}

KeyframeImages::~KeyframeImages() = default;

std::size_t KeyframeImages::size() const { return impl_->slots.size(); }
bool KeyframeImages::has_labels() const { return impl_->has_labels; }

const cv::Mat& KeyframeImages::Image(int i) const {
  impl_->Load(i);
  return impl_->slots[i]->image;
}

const cv::Mat& KeyframeImages::Labels(int i) const {
  impl_->Load(i);
  return impl_->slots[i]->labels;
}

void KeyframeImages::LoadAll() const {
  ParallelFor(size(), [this](std::size_t i) { impl_->Load(static_cast<int>(i)); });
}

std::shared_ptr<KeyframeImages> KeyframeImagesForMap(const Map& map, const Dataset* dataset) {
  std::vector<std::filesystem::path> images, labels;
  bool all_labels = dataset != nullptr;
  for (const Keyframe& keyframe : map.keyframes) {
    images.push_back(keyframe.image_path);
    std::filesystem::path label;
    if (dataset) {
      for (const DatasetFrame& frame : dataset->frames) {
        if (frame.index == keyframe.id && frame.label_path) label = *frame.label_path;
      }
    }
    all_labels &= !label.empty();
    labels.push_back(label);
  }
  if (!all_labels) labels.clear();
  return std::make_shared<KeyframeImages>(std::move(images), std::move(labels));
}

// ---------------------------------------------------------------------------------------------
// The synthesizer

double GroundHeightOfMap(const Map& map) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json& p = map.provenance;
  if (p.is_object() && p.contains("ground_height_m") && p["ground_height_m"].is_number()) {
    const double given = p["ground_height_m"].get<double>();
    return std::isfinite(given) ? given : nan;
  }
  if (map.keyframes.empty() || !p.is_object() || p.value("method", "") != "visual_odometry" ||
      !p.value("metric_scale", false) || !p.contains("options") || !p["options"].is_object()) {
    return nan;
  }
  const nlohmann::json& height = p["options"].value("camera_height_m", nlohmann::json());
  if (!height.is_number()) return nan;
  std::vector<double> z;
  for (const Keyframe& k : map.keyframes) z.push_back(k.world_from_cam.translation.z());
  std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 2), z.end());
  const double ground = z[z.size() / 2] - height.get<double>();
  return std::isfinite(ground) ? ground : nan;
}

ViewSynthesizer::ViewSynthesizer(const Map& map, const SynthesisOptions& options)
    : ViewSynthesizer(map, KeyframeImagesForMap(map, nullptr), options) {}

ViewSynthesizer::ViewSynthesizer(const Map& map, std::shared_ptr<const KeyframeImages> images,
                                 const SynthesisOptions& options)
    : options_(options), keyframes_(map.keyframes), images_(std::move(images)) {
  options_.Check();
  if (keyframes_.empty()) throw InputError("view synthesis: the map has no keyframes");
  if (!images_ || images_->size() != keyframes_.size()) {
    throw InputError("view synthesis: " + std::to_string(images_ ? images_->size() : 0) +
                     " source images for " + std::to_string(keyframes_.size()) + " keyframes");
  }
  for (const Keyframe& keyframe : keyframes_) {
    if (!keyframe.world_from_cam.IsFinite()) {
      throw InputError("view synthesis: keyframe " + std::to_string(keyframe.id) +
                       " has a non-finite pose");
    }
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(map.points.size());
  for (const MapPoint& p : map.points) points.push_back(p.point_in_world);
  const double bucket = options_.bucket_size_m > 0
                            ? options_.bucket_size_m
                            : (map.bucket_size_m > 0 ? map.bucket_size_m : 2.0);
  index_ = BucketIndex(points, bucket);
  if (options_.ground_fallback || options_.ground_under_planes) {
    if (std::isfinite(options_.ground_height_m)) {
      ground_z_ = options_.ground_height_m;
    } else {
      ground_z_ = GroundHeightOfMap(map);
    }
  }
  if (!points.empty()) {
    points_min_ = points_max_ = points.front();
    for (const Eigen::Vector3d& p : points) {
      points_min_ = points_min_.cwiseMin(p);
      points_max_ = points_max_.cwiseMax(p);
    }
  }
}

GeneratedView ViewSynthesizer::Generate(const Rigid3d& world_from_cam) const {
  return Generate(world_from_cam, options_.camera);
}

namespace {

using Clock = std::chrono::steady_clock;

// sky_fewest_points: counting the points a panorama sees in a window's directions stops here.
constexpr int kSkyPointCap = 256;
// Map points in a source's line of sight are counted up to this (line_of_sight_fewest).
constexpr int kLineOfSightCountLimit = 64;
// sky_lift_max_deg: the directions are turned upwards in steps of this.
constexpr double kSkyLiftStepDeg = 5.0;
// sky_visibility_column: the column checked above an empty window reaches this elevation.
constexpr double kSkyColumnTopDeg = 80.0;
double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

struct KeyframeGeometry {
  Rigid3d cam_from_world;
  Eigen::Vector3d centre;
  Eigen::Vector3d forward;
};

// A plane n . X = d (camera frame, n away from the camera) through `points` when they
// support one: at least `min_points`, spread over more than a line, residuals within 5 % of
// their depth, and not seen at a grazing angle along `ray`.
bool FitPlane(const std::vector<Eigen::Vector3f>& points, int min_points,
              const Eigen::Vector3d& ray, Eigen::Vector3d* normal, double* distance) {
  if (min_points <= 0 || static_cast<int>(points.size()) < min_points) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
  const Eigen::Vector3d values = eigen.eigenvalues();           // ascending
  if (std::sqrt(std::max(0.0, values(1))) < 0.1) return false;  // collinear or one spot
  if (std::sqrt(std::max(0.0, values(0))) > 0.05 * mean.z() + 0.05) return false;
  Eigen::Vector3d n = eigen.eigenvectors().col(0).normalized();
  if (n.dot(mean) < 0) n = -n;
  if (n.dot(ray.normalized()) < 0.3) return false;
  *normal = n;
  *distance = n.dot(mean);
  return *distance > 0;
}

// The pyramid from `apex` through the quadrilateral `corners` (in order), from `near_m`
// beyond the apex up to `far_m` along the direction to `centre`.
Frustum PyramidTo(const Eigen::Vector3d& apex, const Eigen::Vector3d* corners,
                  const Eigen::Vector3d& centre, double near_m, double far_m) {
  Frustum f;
  const Eigen::Vector3d axis = (centre - apex).normalized();
  for (int c = 0; c < 4; ++c) {
    Eigen::Vector3d n = (corners[c] - apex).cross(corners[(c + 1) % 4] - apex);
    if (n.dot(centre - apex) < 0) n = -n;
    f.planes.push_back(Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(apex)));
  }
  f.planes.push_back(Eigen::Vector4d(axis.x(), axis.y(), axis.z(), -axis.dot(apex) - near_m));
  f.planes.push_back(Eigen::Vector4d(-axis.x(), -axis.y(), -axis.z(), axis.dot(apex) + far_m));
  return f;
}

}  // namespace

GeneratedView ViewSynthesizer::Generate(const Rigid3d& world_from_cam, const Camera& camera) const {
  const Clock::time_point start = Clock::now();
  if (!world_from_cam.IsFinite()) throw InputError("view synthesis: the pose is not finite");
  if (camera.model() != CameraModel::kPinhole || camera.HasDistortion()) {
    throw InputError("view synthesis: new views must be pinhole cameras without distortion");
  }
  CheckImagePixels(camera);
  GeneratedView view;
  view.camera = camera;
  view.world_from_cam = world_from_cam;
  const int window_px = options_.window_px;
  const std::vector<cv::Rect> rects = WindowGrid(camera.width(), camera.height(), window_px);

  // Points of the view, binned by the window they project into.
  const Frustum frustum = Frustum::ForView(camera, world_from_cam, options_.near_m, options_.far_m);
  const Rigid3d cam_from_world = world_from_cam.Inverse();
  const Eigen::Matrix3d R = cam_from_world.RotationMatrix();
  std::vector<int> counts(rects.size(), 0);
  std::vector<double> depth_sums(rects.size(), 0.0);
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  // Per-window points in this camera's frame, for the front-surface rule and plane fits.
  std::vector<std::vector<Eigen::Vector3f>> window_points;
  // The front surface without plane fits comes from the index (window_front.h), below.
  const bool fronts_from_index =
      options_.window_depth == WindowDepth::kFrontSurface && options_.plane_fit_min_points == 0;
  if (fronts_from_index) {
  } else if (options_.window_depth == WindowDepth::kFrontSurface ||
             options_.plane_fit_min_points > 0) {
    const int cols = (camera.width() + window_px - 1) / window_px;
    const int rows = (camera.height() + window_px - 1) / window_px;
    window_points.resize(rects.size());
    const std::vector<int> inside = index_.Query(frustum);
    for (int i : inside) {
      const Eigen::Vector3d pc = cam_from_world * index_.points()[i];
      const int col = std::clamp(
          static_cast<int>(std::floor((fx * pc.x() / pc.z() + cx + 0.5) / window_px)), 0, cols - 1);
      const int row = std::clamp(
          static_cast<int>(std::floor((fy * pc.y() / pc.z() + cy + 0.5) / window_px)), 0, rows - 1);
      window_points[row * cols + col].push_back(pc.cast<float>());
    }
    for (std::size_t w = 0; w < rects.size(); ++w) {
      counts[w] = static_cast<int>(window_points[w].size());
    }
    view.points_in_view = static_cast<int>(inside.size());
  } else {
    view.points_in_view =
        index_.BinIntoWindows(frustum, cam_from_world, camera, window_px, &counts, &depth_sums);
  }

  // Keyframe geometry relative to this view.
  const std::size_t keyframe_count = keyframes_.size();
  std::vector<KeyframeGeometry> geometry(keyframe_count);
  const Eigen::Vector3d forward = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  int sky_keyframe = -1, closest_direction = -1;
  double sky_distance = std::numeric_limits<double>::infinity();
  double closest_angle = std::numeric_limits<double>::infinity();
  const double max_angle = DegToRad(options_.sky_max_angle_deg);
  for (std::size_t k = 0; k < keyframe_count; ++k) {
    const Rigid3d& world_from_kf = keyframes_[k].world_from_cam;
    geometry[k].cam_from_world = world_from_kf.Inverse();
    geometry[k].centre = world_from_kf.translation;
    geometry[k].forward = world_from_kf.rotation * Eigen::Vector3d::UnitZ();
    const double angle = std::acos(std::clamp(geometry[k].forward.dot(forward), -1.0, 1.0));
    if (angle < closest_angle) {
      closest_angle = angle;
      closest_direction = static_cast<int>(k);
    }
    // Among the keyframes within the angle limit, the nearest: sky is at infinity, but a
    // window without points may also hold distant objects, which the nearest image shows best.
    const double distance = (geometry[k].centre - world_from_cam.translation).norm();
    if (angle <= max_angle && distance < sky_distance) {
      sky_distance = distance;
      sky_keyframe = static_cast<int>(k);
    }
  }
  const bool sky_within_limit = sky_keyframe >= 0;
  if (!sky_within_limit) sky_keyframe = closest_direction;
  // The panorama nearest to the viewpoint: it looks in every direction.
  int nearest_panorama = -1;
  double panorama_distance = std::numeric_limits<double>::infinity();
  if (options_.sky_from_nearest_panorama) {
    for (std::size_t k = 0; k < keyframe_count; ++k) {
      if (keyframes_[k].camera.model() != CameraModel::kEquirectangular) continue;
      const double distance = (geometry[k].centre - world_from_cam.translation).norm();
      if (distance < panorama_distance) {
        panorama_distance = distance;
        nearest_panorama = static_cast<int>(k);
      }
    }
  }
  // The panoramas nearest to the viewpoint, nearest first, for the visibility check.
  std::vector<int> panoramas_by_distance;
  if (nearest_panorama >= 0 && options_.sky_visibility_candidates > 0) {
    std::vector<std::pair<double, int>> by_distance;
    for (std::size_t k = 0; k < keyframe_count; ++k) {
      if (keyframes_[k].camera.model() != CameraModel::kEquirectangular) continue;
      by_distance.push_back(
          {(geometry[k].centre - world_from_cam.translation).squaredNorm(), static_cast<int>(k)});
    }
    const std::size_t keep =
        std::min(by_distance.size(), static_cast<std::size_t>(options_.sky_visibility_candidates));
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<long>(keep),
                      by_distance.end());
    for (std::size_t i = 0; i < keep; ++i) panoramas_by_distance.push_back(by_distance[i].second);
  }

  const Eigen::Matrix3d K_new_inv = camera.K().inverse();
  auto ray_of = [&](double u, double v) {
    return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0);
  };
  // The rotation-only mapping from keyframe k, its directions first turned by `lift` (world
  // frame; kSkyLifted).
  auto fill_rotation = [&](WindowRecord* record, int k, bool within_limit,
                           const Eigen::Quaterniond& lift = Eigen::Quaterniond::Identity()) {
    const Rigid3d lifted_pose(lift * world_from_cam.rotation, world_from_cam.translation);
    const Rigid3d src_from_new = geometry[k].cam_from_world * lifted_pose;
    const Eigen::Matrix3d R_sn = src_from_new.RotationMatrix();
    const cv::Rect& r = record->rect;
    const Eigen::Vector3d centre_ray =
        ray_of(r.x + 0.5 * (r.width - 1), r.y + 0.5 * (r.height - 1));
    VirtualViewOf(keyframes_[k].camera, R_sn * centre_ray, &record->source_from_virtual,
                  &record->virtual_K);
    record->homography =
        record->virtual_K * record->source_from_virtual.transpose() * R_sn * K_new_inv;
    record->source_keyframe = k;
    record->rule = within_limit ? FillRule::kSkyRotation : FillRule::kSkyRotationBeyond5Deg;
    record->direction_angle_deg =
        RadToDeg(std::acos(std::clamp(geometry[k].forward.dot(forward), -1.0, 1.0)));
  };

  // The ground plane n . X = d in this camera's frame (n pointing away from the camera).
  const bool ground_known = std::isfinite(ground_z_) && world_from_cam.translation.z() > ground_z_;
  const bool with_ground = ground_known && options_.ground_fallback;
  const bool planes_on_ground = ground_known && options_.ground_under_planes;
  const Eigen::Vector3d ground_normal = -(R * Eigen::Vector3d::UnitZ());
  const double ground_distance = world_from_cam.translation.z() - ground_z_;

  // Plane depth of every window with points, then of empty windows from their neighbours.
  const int grid_cols = (camera.width() + window_px - 1) / window_px;
  const int grid_rows = (camera.height() + window_px - 1) / window_px;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> plane_depth(rects.size(), nan), neighbour_depth(rects.size(), nan);
  // Fitted planes (n . X = d, camera frame) of windows whose front points support one.
  std::vector<Eigen::Vector3d> fitted_normal(rects.size(), Eigen::Vector3d::UnitZ());
  std::vector<double> fitted_distance(rects.size(), nan);
  // Windows whose front points lie on the ground plane (ground_under_planes): mapped through it.
  std::vector<char> front_on_ground(rects.size(), 0);
  std::vector<float> depths;
  std::vector<Eigen::Vector3f> front;
  synthesis_detail::WindowFronts fronts;
  if (fronts_from_index) {
    synthesis_detail::FrontSurfaceSettings settings;
    settings.gap = options_.front_surface_gap;
    settings.min_points = options_.min_points_per_window;
    settings.check_ground = planes_on_ground;
    settings.ground_normal = ground_normal;
    settings.ground_distance = ground_distance;
    synthesis_detail::FrontSurfaces(index_, frustum, cam_from_world, camera, window_px, settings,
                                    &fronts);
    counts = fronts.counts;
    view.points_in_view = fronts.points_in_view;
  }
  for (std::size_t w = 0; w < rects.size(); ++w) {
    if (counts[w] < options_.min_points_per_window) continue;
    if (fronts_from_index) {
      plane_depth[w] = fronts.plane_depth[w];
      front_on_ground[w] = fronts.on_ground[w];
      continue;
    }
    if (window_points.empty()) {
      plane_depth[w] = depth_sums[w] / counts[w];
      continue;
    }
    std::vector<Eigen::Vector3f>& points = window_points[w];
    std::sort(points.begin(), points.end(),
              [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
    depths.clear();
    for (const Eigen::Vector3f& p : points) depths.push_back(p.z());
    auto [begin, end] = synthesis_detail::FrontGroupOfSorted(depths, options_.front_surface_gap);
    if (options_.window_depth == WindowDepth::kMean) {
      begin = 0;
      end = depths.size();
      double sum = 0;
      for (float z : depths) sum += z;
      plane_depth[w] = sum / static_cast<double>(depths.size());
    } else {
      plane_depth[w] = depths[begin + (end - begin) / 2];
    }
    front.assign(points.begin() + static_cast<long>(begin),
                 points.begin() + static_cast<long>(end));
    const cv::Rect& r = rects[w];
    const Eigen::Vector3d centre_ray((r.x + 0.5 * (r.width - 1) - cx) / fx,
                                     (r.y + 0.5 * (r.height - 1) - cy) / fy, 1.0);
    if (planes_on_ground) {
      std::size_t on = 0;
      for (const Eigen::Vector3f& p : front) {
        const double off = std::abs(ground_normal.dot(p.cast<double>()) - ground_distance);
        on += off < std::max(0.25, 0.03 * p.z()) ? 1 : 0;
      }
      front_on_ground[w] = 4 * on >= 3 * front.size();
    }
    Eigen::Vector3d n;
    double d = 0;
    if (FitPlane(front, options_.plane_fit_min_points, centre_ray, &n, &d)) {
      fitted_normal[w] = n;
      fitted_distance[w] = d;
    }
  }
  if (options_.neighbour_depth_min > 0) {
    std::vector<float> around;
    for (int row = 0; row < grid_rows; ++row) {
      for (int col = 0; col < grid_cols; ++col) {
        const int w = row * grid_cols + col;
        if (std::isfinite(plane_depth[w])) continue;
        around.clear();
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int r2 = row + dr, c2 = col + dc;
            if ((dr == 0 && dc == 0) || r2 < 0 || c2 < 0 || r2 >= grid_rows || c2 >= grid_cols) {
              continue;
            }
            const double d = plane_depth[r2 * grid_cols + c2];
            if (std::isfinite(d)) around.push_back(static_cast<float>(d));
          }
        }
        if (static_cast<int>(around.size()) < options_.neighbour_depth_min) continue;
        std::sort(around.begin(), around.end());
        if (around.back() > options_.front_surface_gap * around.front()) continue;
        neighbour_depth[w] = around[around.size() / 2];
      }
    }
  }

  if (options_.neighbour_bracket_reach > 0) {
    // An empty window between two planes of its row (or else of its column), each within
    // the reach and agreeing within front_surface_gap, takes the depth interpolated between
    // them: the sparse map leaves holes inside the facades it saw.
    const int reach = options_.neighbour_bracket_reach;
    auto bracket = [&](int row, int col, int drow, int dcol) {
      int steps[2] = {0, 0};
      double found[2] = {nan, nan};
      for (int side = 0; side < 2; ++side) {
        const int sign = side == 0 ? -1 : 1;
        for (int k = 1; k <= reach; ++k) {
          const int r2 = row + sign * k * drow, c2 = col + sign * k * dcol;
          if (r2 < 0 || c2 < 0 || r2 >= grid_rows || c2 >= grid_cols) break;
          const double d = plane_depth[r2 * grid_cols + c2];
          if (std::isfinite(d)) {
            found[side] = d;
            steps[side] = k;
            break;
          }
        }
      }
      if (!std::isfinite(found[0]) || !std::isfinite(found[1])) return nan;
      if (std::max(found[0], found[1]) >
          options_.front_surface_gap * std::min(found[0], found[1])) {
        return nan;
      }
      const double t = static_cast<double>(steps[0]) / (steps[0] + steps[1]);
      return (1 - t) * found[0] + t * found[1];
    };
    for (int row = 0; row < grid_rows; ++row) {
      for (int col = 0; col < grid_cols; ++col) {
        const int w = row * grid_cols + col;
        if (std::isfinite(plane_depth[w]) || std::isfinite(neighbour_depth[w])) continue;
        double d = bracket(row, col, 0, 1);
        if (!std::isfinite(d)) d = bracket(row, col, 1, 0);
        neighbour_depth[w] = d;
      }
    }
  }

  view.windows.resize(rects.size());
  std::vector<double> distance2(keyframe_count), score(keyframe_count);
  std::vector<int> order, nearest_order;
  for (std::size_t w = 0; w < rects.size(); ++w) {
    WindowRecord& record = view.windows[w];
    record.rect = rects[w];
    record.point_count = counts[w];
    const cv::Rect& r = rects[w];
    const double x0 = r.x - 0.5, x1 = r.x + r.width - 0.5, y0 = r.y - 0.5,
                 y1 = r.y + r.height - 0.5;
    const Eigen::Vector3d rays[5] = {ray_of(x0, y0), ray_of(x1, y0), ray_of(x1, y1), ray_of(x0, y1),
                                     ray_of(0.5 * (x0 + x1), 0.5 * (y0 + y1))};
    // The plane n . X = d of the window: parallel to the image at the mean point depth, or,
    // without points, the ground when all four corner rays meet it within far_m.
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double distance = 0;
    bool ground = false;
    const bool from_neighbours =
        !std::isfinite(plane_depth[w]) && std::isfinite(neighbour_depth[w]);
    bool fitted = std::isfinite(fitted_distance[w]);
    for (int c = 0; c < 4 && fitted; ++c)
      fitted = fitted_normal[w].dot(rays[c].normalized()) > 0.05;
    bool points_on_ground = front_on_ground[w];
    for (int c = 0; c < 4 && points_on_ground; ++c)
      points_on_ground = ground_normal.dot(rays[c].normalized()) > 0.05;
    if (points_on_ground) {
      normal = ground_normal;
      distance = ground_distance;
      record.plane_depth_m = plane_depth[w];
    } else if (fitted) {
      normal = fitted_normal[w];
      distance = fitted_distance[w];
      record.plane_depth_m = plane_depth[w];
    } else if (std::isfinite(plane_depth[w]) || from_neighbours) {
      distance = from_neighbours ? neighbour_depth[w] : plane_depth[w];
      record.plane_depth_m = distance;
    } else if (with_ground) {
      ground = true;
      for (int c = 0; c < 4 && ground; ++c) {
        const double along = ground_normal.dot(rays[c]);
        ground = along > 0 && ground_distance / along * rays[c].norm() <= options_.far_m;
      }
      normal = ground_normal;
      distance = ground_distance;
    }
    if (!std::isfinite(plane_depth[w]) && !from_neighbours && !ground) {
      const bool above_horizon = (world_from_cam.rotation * rays[4]).normalized().z() > 1e-9;
      if (nearest_panorama >= 0 && above_horizon) {
        // The nearest candidate that sees the window's directions free of map points: this
        // window's frustum moved to the panorama's centre holds none.
        // With sky_fewest_points and none free, the one that sees the fewest. The directions
        // checked: the window widened by sky_visibility_margin_px on every side.
        const int margin = options_.sky_visibility_margin_px;
        cv::Rect checked(r.x - margin, r.y - margin, r.width + 2 * margin, r.height + 2 * margin);
        // sky_visibility_column: the directions up to kSkyColumnTopDeg above the horizon.
        if (options_.sky_visibility_column) {
          const int top = std::min(
              checked.y,
              static_cast<int>(std::floor(cy - fy * std::tan(DegToRad(kSkyColumnTopDeg)))));
          checked = cv::Rect(checked.x, top, checked.width, checked.y + checked.height - top);
        }
        int panorama = nearest_panorama;
        int fewest = options_.sky_fewest_points ? kSkyPointCap : 1;
        bool free = false;
        for (int k : panoramas_by_distance) {
          const Rigid3d at_panorama(world_from_cam.rotation, geometry[k].centre);
          const Frustum directions =
              Frustum::ForWindow(camera, at_panorama, checked, options_.near_m, options_.far_m);
          const int count = index_.CountInside(directions, fewest);
          if (count == 0) {
            panorama = k;
            free = true;
            break;
          }
          if (count < fewest) {
            fewest = count;
            panorama = k;
          }
        }
        // None free: the map sees nothing in these directions from the viewpoint, but every
        // candidate sees an object there (from the road, the buildings and crowns beside it
        // rise higher). The nearest panorama's directions turned upwards until they are free.
        double lift_deg = 0;
        Eigen::Quaterniond lift = Eigen::Quaterniond::Identity();
        if (!free && !panoramas_by_distance.empty() && options_.sky_lift_max_deg > 0) {
          panorama = nearest_panorama;
          const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
          const Eigen::Vector3d axis =
              (world_from_cam.rotation * rays[4]).normalized().cross(up).normalized();
          for (double deg = kSkyLiftStepDeg; deg <= options_.sky_lift_max_deg + 1e-9;
               deg += kSkyLiftStepDeg) {
            const Eigen::Quaterniond turn(Eigen::AngleAxisd(DegToRad(deg), axis));
            const Rigid3d at_panorama(turn * world_from_cam.rotation, geometry[panorama].centre);
            const Frustum directions =
                Frustum::ForWindow(camera, at_panorama, checked, options_.near_m, options_.far_m);
            if (index_.CountInside(directions, 1) == 0) {
              lift_deg = deg;
              lift = turn;
              break;
            }
          }
        }
        fill_rotation(&record, panorama, true, lift);
        if (lift_deg > 0) {
          record.rule = FillRule::kSkyLifted;
          record.sky_lift_deg = lift_deg;
          ++view.sky_lifted_windows;
        }
      } else {
        fill_rotation(&record, sky_keyframe, sky_within_limit);
      }
      ++view.empty_windows;
      continue;
    }
    // A plane standing on the ground: where the ground is nearer along a ray, the ray ends
    // there.
    bool on_ground = false;
    if (planes_on_ground && !ground && !points_on_ground) {
      for (int c = 0; c < 5 && !on_ground; ++c) {
        on_ground = ground_normal.dot(rays[c]) / ground_distance > normal.dot(rays[c]) / distance;
      }
    }
    // The plane patch: the window's corner rays and centre ray cut by the plane (or by the
    // ground where it is nearer).
    Eigen::Vector3d patch_in_world[5];
    for (int c = 0; c < 5; ++c) {
      double inverse_depth = normal.dot(rays[c]) / distance;
      if (on_ground)
        inverse_depth = std::max(inverse_depth, ground_normal.dot(rays[c]) / ground_distance);
      patch_in_world[c] = world_from_cam * (rays[c] / inverse_depth);
    }
    // Keyframes on this camera's side of the plane that see the patch (all of it).
    auto sees = [&](int k, bool whole) {
      const Eigen::Vector3d kf_in_new = cam_from_world * geometry[k].centre;
      if (normal.dot(kf_in_new) >= distance) return false;
      const Camera& kf_camera = keyframes_[k].camera;
      for (int c = whole ? 0 : 4; c < 5; ++c) {
        const auto pixel = kf_camera.Project(geometry[k].cam_from_world * patch_in_world[c]);
        if (!pixel || !kf_camera.IsInside(*pixel)) return false;
      }
      return true;
    };
    const Eigen::Vector3d view_ray = (patch_in_world[4] - world_from_cam.translation).normalized();
    // The patch lies on the ground: its front points do, or the ground of a plane standing on
    // it at the window's centre.
    const bool patch_on_ground =
        points_on_ground || (on_ground && ground_normal.dot(rays[4]) / ground_distance >
                                              normal.dot(rays[4]) / distance);
    const bool by_distance = options_.source_choice == SourceChoice::kNearest ||
                             (options_.ground_source_nearest && (patch_on_ground || ground));
    const double reach =
        options_.angle_source_reach * (patch_in_world[4] - world_from_cam.translation).norm();
    for (std::size_t k = 0; k < keyframe_count; ++k) {
      distance2[k] = (geometry[k].centre - patch_in_world[4]).squaredNorm();
      if (by_distance) {
        score[k] = distance2[k];
      } else if (reach > 0 && distance2[k] > reach * reach) {
        score[k] = 2.0 + std::sqrt(distance2[k]);  // after every keyframe within the reach
      } else {
        // 1 - cos of the angle at the patch between this view's ray and the keyframe's.
        score[k] = 1.0 - view_ray.dot((patch_in_world[4] - geometry[k].centre).normalized());
      }
    }
    const int nearest =
        static_cast<int>(std::min_element(score.begin(), score.end()) - score.begin());
    int chosen = -1;
    bool whole = true;
    auto sort_by_score = [&] {
      if (!order.empty()) return;
      order.resize(keyframe_count);
      for (std::size_t k = 0; k < keyframe_count; ++k) order[k] = static_cast<int>(k);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return score[a] < score[b]; });
    };
    order.clear();
    if (options_.line_of_sight_candidates > 0) {
      // The first keyframe by the rule that sees the whole patch with nothing in front of it.
      sort_by_score();
      int tried = 0;
      // Points in the way of the chosen candidate (without the fewest rule 1 means some).
      int fewest = options_.line_of_sight_fewest ? kLineOfSightCountLimit + 1 : 1;
      // Map points in the pyramid from keyframe k's centre to the patch, counted up to limit.
      auto points_in_the_way = [&](int k, int limit) {
        const double reach = (patch_in_world[4] - geometry[k].centre).norm();
        if (reach * options_.line_of_sight_fraction <= 0.5) return 0;
        const Frustum line = PyramidTo(geometry[k].centre, patch_in_world, patch_in_world[4], 0.5,
                                       options_.line_of_sight_fraction * reach);
        return index_.CountInside(line, limit);
      };
      for (int k : order) {
        if (tried >= options_.line_of_sight_candidates) break;
        if (!sees(k, true)) continue;
        if (chosen < 0) chosen = k;
        ++tried;
        const int in_the_way = points_in_the_way(k, options_.line_of_sight_fewest ? fewest : 1);
        if (in_the_way == 0) {
          chosen = k;
          fewest = 0;
          break;
        }
        if (options_.line_of_sight_fewest && in_the_way < fewest) {
          chosen = k;
          fewest = in_the_way;
        }
      }
      // line_of_sight_nearest: none of the rule's candidates is clear; the keyframes nearest
      // to the patch may see it from beside whatever stands in front of it along the ray.
      if (chosen >= 0 && fewest > 0 && options_.line_of_sight_nearest > 0) {
        nearest_order.resize(keyframe_count);
        for (std::size_t k = 0; k < keyframe_count; ++k) nearest_order[k] = static_cast<int>(k);
        std::sort(nearest_order.begin(), nearest_order.end(),
                  [&](int a, int b) { return distance2[a] < distance2[b]; });
        int nearest_tried = 0;
        for (int k : nearest_order) {
          if (nearest_tried >= options_.line_of_sight_nearest) break;
          if (!sees(k, true)) continue;
          ++nearest_tried;
          const int in_the_way = points_in_the_way(k, fewest);
          if (in_the_way < fewest) {
            chosen = k;
            fewest = in_the_way;
            if (fewest == 0) break;
          }
        }
      }
      if (chosen >= 0) record.line_of_sight_points = std::min(fewest, kLineOfSightCountLimit);
    }
    // occluded_ground_nearby: a ground patch that no candidate sees clear is pasted as the
    // empty windows below the horizon are (rule ground_nearby).
    if (options_.occluded_ground_nearby && patch_on_ground && record.line_of_sight_points > 0) {
      fill_rotation(&record, sky_keyframe, sky_within_limit);
      record.rule = FillRule::kGroundNearby;
      ++view.ground_nearby_windows;
      continue;
    }
    if (chosen < 0 && sees(nearest, true)) {
      chosen = nearest;
    } else if (chosen < 0) {
      sort_by_score();
      for (int k : order) {
        if (sees(k, true)) {
          chosen = k;
          break;
        }
      }
      if (chosen < 0) {
        whole = false;
        for (int k : order) {
          if (sees(k, false)) {
            chosen = k;
            break;
          }
        }
      }
    }
    if (ground && (chosen < 0 || !whole ||
                   distance2[chosen] > options_.ground_max_source_distance_m *
                                           options_.ground_max_source_distance_m)) {
      chosen = -1;
    }
    if (chosen < 0) {
      // No keyframe sees the patch at all: the rotation rule is the best left.
      fill_rotation(&record, sky_keyframe, sky_within_limit);
      record.patch_fully_visible = false;
      if (ground) ++view.empty_windows;
      continue;
    }
    const Rigid3d src_from_new = geometry[chosen].cam_from_world * world_from_cam;
    const Eigen::Matrix3d R_sn = src_from_new.RotationMatrix();
    // Points X on the plane n . X = d of the new camera map to R X + t (n^T X) / d.
    const Eigen::Matrix3d plane_map =
        R_sn + src_from_new.translation * normal.transpose() / distance;
    VirtualViewOf(keyframes_[chosen].camera, geometry[chosen].cam_from_world * patch_in_world[4],
                  &record.source_from_virtual, &record.virtual_K);
    record.homography =
        record.virtual_K * record.source_from_virtual.transpose() * plane_map * K_new_inv;
    if (on_ground) {
      record.ground_homography =
          record.virtual_K * record.source_from_virtual.transpose() *
          (R_sn + src_from_new.translation * ground_normal.transpose() / ground_distance) *
          K_new_inv;
      record.plane_inverse_depth = K_new_inv.transpose() * normal / distance;
      record.ground_inverse_depth = K_new_inv.transpose() * ground_normal / ground_distance;
      ++view.plane_on_ground_windows;
    }
    record.source_keyframe = chosen;
    record.rule = on_ground         ? FillRule::kPlaneOnGround
                  : from_neighbours ? FillRule::kNeighbourDepth
                                    : FillRule::kHomography;
    record.patch_fully_visible = whole;
    record.ground_plane = ground || points_on_ground;
    record.plane_normal = normal;
    record.plane_distance_m = distance;
    if (ground) ++view.ground_windows;
    record.source_distance_m = std::sqrt(distance2[chosen]);
    record.direction_angle_deg =
        RadToDeg(std::acos(std::clamp(geometry[chosen].forward.dot(forward), -1.0, 1.0)));
  }
  view.timings.lookup_ms = MsSince(start);

  // Warping.
  const Clock::time_point warp_start = Clock::now();
  // The warp writes every pixel of the windows it maps; only the others are filled here.
  view.image = cv::Mat(camera.height(), camera.width(), CV_8UC3);
  if (images_->has_labels()) {
    view.labels = cv::Mat(camera.height(), camera.width(), CV_8UC1, cv::Scalar(0));
  }
  ViewWarper warper(options_.unfilled_gray, &view.image, &view.labels);
  for (WindowRecord& record : view.windows) {
    if (record.source_keyframe < 0) {
      view.image(record.rect).setTo(cv::Scalar::all(options_.unfilled_gray));
      record.unfilled_pixels = record.rect.area();
      view.unfilled_pixels += record.unfilled_pixels;
      continue;
    }
    record.unfilled_pixels = warper.Warp(
        record, keyframes_[record.source_keyframe].camera, options_.mapping_grid_px,
        images_->Image(record.source_keyframe), images_->Labels(record.source_keyframe));
    view.unfilled_pixels += record.unfilled_pixels;
  }
  warper.Flush();
  FillFromOtherSources(keyframes_, *images_, options_.second_source_candidates,
                       options_.mapping_grid_px, &view);
  view.timings.warp_ms = MsSince(warp_start);
  view.timings.total_ms = MsSince(start);

  if (view.points_in_view == 0) {
    view.warnings.push_back(
        "no map point is visible from this pose; every window was filled "
        "by the rotation-only rule");
  }
  if (!sky_within_limit) {
    view.warnings.push_back("no keyframe looks within " +
                            std::to_string(options_.sky_max_angle_deg) +
                            " degrees of this view; windows without points use the closest one");
  }
  if (!index_.points().empty()) {
    const Eigen::Vector3d& p = world_from_cam.translation;
    const double margin = 20.0;
    if ((p.array() < points_min_.array() - margin).head<2>().any() ||
        (p.array() > points_max_.array() + margin).head<2>().any()) {
      view.warnings.push_back("the pose lies outside the map (more than 20 m beyond its points)");
    }
  }
  return view;
}

std::optional<Eigen::Vector2d> SourcePixelOf(const WindowRecord& record,
                                             const Camera& source_camera,
                                             const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d q =
      HomographyAt(record, pixel.x(), pixel.y()) * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
  const Eigen::Vector3d ray = record.source_from_virtual * record.virtual_K.inverse() * q;
  return source_camera.Project(ray);
}

std::vector<Eigen::Vector2d> EngineSamplePositions(const WindowRecord& record,
                                                   const Camera& source_camera,
                                                   int mapping_grid_px) {
  std::vector<Eigen::Vector2f> positions;
  ComputeSamplePositions(record, source_camera, mapping_grid_px, &positions);
  std::vector<Eigen::Vector2d> result;
  result.reserve(positions.size());
  for (const Eigen::Vector2f& p : positions) result.push_back(p.cast<double>());
  return result;
}

nlohmann::json GeneratedViewRecordsToJson(const GeneratedView& view) {
  auto matrix = [](const Eigen::Matrix3d& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
    return rows;
  };
  nlohmann::json windows = nlohmann::json::array();
  for (const WindowRecord& w : view.windows) {
    windows.push_back(
        {{"rect", {w.rect.x, w.rect.y, w.rect.width, w.rect.height}},
         {"point_count", w.point_count},
         {"plane_depth_m", w.plane_depth_m},
         {"source_keyframe", w.source_keyframe},
         {"source_distance_m", w.source_distance_m},
         {"direction_angle_deg", w.direction_angle_deg},
         {"patch_fully_visible", w.patch_fully_visible},
         {"line_of_sight_points", w.line_of_sight_points},
         {"rule", FillRuleName(w.rule)},
         {"ground_plane", w.ground_plane},
         {"plane_normal", {w.plane_normal.x(), w.plane_normal.y(), w.plane_normal.z()}},
         {"plane_distance_m", w.plane_distance_m},
         {"homography", matrix(w.homography)},
         {"ground_homography", matrix(w.ground_homography)},
         {"plane_inverse_depth",
          {w.plane_inverse_depth.x(), w.plane_inverse_depth.y(), w.plane_inverse_depth.z()}},
         {"ground_inverse_depth",
          {w.ground_inverse_depth.x(), w.ground_inverse_depth.y(), w.ground_inverse_depth.z()}},
         {"source_from_virtual", matrix(w.source_from_virtual)},
         {"virtual_K", matrix(w.virtual_K)},
         {"unfilled_pixels", w.unfilled_pixels},
         {"second_source_pixels", w.second_source_pixels},
         {"sky_lift_deg", w.sky_lift_deg}});
  }
  const Rigid3d& p = view.world_from_cam;
  return {{"format", "viewseq-window-records"},
          {"version", 1},
          {"camera", view.camera.ToString()},
          {"pose",
           {p.translation.x(), p.translation.y(), p.translation.z(), p.rotation.x(), p.rotation.y(),
            p.rotation.z(), p.rotation.w()}},
          {"points_in_view", view.points_in_view},
          {"empty_windows", view.empty_windows},
          {"ground_windows", view.ground_windows},
          {"plane_on_ground_windows", view.plane_on_ground_windows},
          {"sky_lifted_windows", view.sky_lifted_windows},
          {"ground_nearby_windows", view.ground_nearby_windows},
          {"unfilled_pixels", view.unfilled_pixels},
          {"timings_ms",
           {{"lookup", view.timings.lookup_ms},
            {"warp", view.timings.warp_ms},
            {"total", view.timings.total_ms}}},
          {"warnings", view.warnings},
          {"windows", windows}};
}

}  // namespace viewseq
