#include "engine/mapping/posed_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/core/statistics.h"
#include "engine/geometry/triangulation.h"
#include "engine/mapping/map_io.h"
#include "engine/mapping/pair_front_end.h"
#include "engine/mapping/relative_pose.h"
#include "engine/mapping/triangulation.h"

namespace viewseq {
namespace {

// Union-find over (image, keypoint) observations, to merge pairwise matches into tracks.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t Find(std::size_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void Union(std::size_t a, std::size_t b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

void PosedMapOptions::Check() const {
  CheckOption(max_features >= 100, "max_features", "must be at least 100");
  CheckOption(ratio_test > 0 && ratio_test < 1, "ratio_test", "must be in (0, 1)");
  CheckOption(pair_window >= 1, "pair_window", "must be at least 1");
  CheckOption(max_epipolar_px > 0, "max_epipolar_px", "must be positive");
  CheckOption(max_reprojection_px > 0, "max_reprojection_px", "must be positive");
  CheckOption(min_parallax_deg >= 0 && min_parallax_deg < 90, "min_parallax_deg",
              "must be in [0, 90)");
  CheckOption(min_observations >= 2, "min_observations", "must be at least 2");
  CheckOption(bucket_size_m > 0, "bucket_size_m", "must be positive");
  front_end.Check();
  flow.Check();
  CheckFinite(flow_baseline_of_spacing, "flow_baseline_of_spacing");
  CheckOption(flow_baseline_of_spacing > 0, "flow_baseline_of_spacing", "must be positive");
}

FlowPointReport AddPosedMapFlowPoints(const PosedMapOptions& options, Map* map,
                                      const Progress& progress) {
  std::vector<double> spacing;
  for (std::size_t k = 1; k < map->keyframes.size(); ++k) {
    const double d = (map->keyframes[k].world_from_cam.translation -
                      map->keyframes[k - 1].world_from_cam.translation)
                         .norm();
    if (d > 0) spacing.push_back(d);
  }
  if (spacing.empty()) return {};
  FlowPointOptions flow = options.flow;
  flow.baseline_m = options.flow_baseline_of_spacing * Median(spacing);
  return AddFlowPoints(flow, map, progress);
}

Map BuildPosedMap(const Dataset& dataset, const PosedMapOptions& options, const Progress& progress,
                  MappingReport* report_out) {
  options.Check();
  const auto start_time = std::chrono::steady_clock::now();
  const int n = static_cast<int>(dataset.frames.size());
  if (n < 2) throw ComputationError("a posed map needs at least 2 images");
  std::vector<Rigid3d> world_from_cam(static_cast<std::size_t>(n));
  std::vector<Camera> cameras(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const DatasetFrame& frame = dataset.frames[i];
    if (!frame.world_from_cam_truth) {
      throw InputError(frame.image_path.string(), 0, "pose",
                       "frame has no known pose (--posed needs a Strecha scene or "
                       "groundtruth.tum)");
    }
    world_from_cam[i] = *frame.world_from_cam_truth;
    cameras[i] = dataset.per_frame_cameras.empty() ? dataset.camera : dataset.per_frame_cameras[i];
  }
  MappingReport report;
  report.method = "posed";
  report.dataset = dataset.root.string();
  report.scale_source = "given";
  report.metric_scale = true;

  // Features.
  std::vector<ImageFeatures> features(static_cast<std::size_t>(n));
  std::vector<cv::Mat> images(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    progress.Update(0.4 * i / n, "features");
    const DatasetFrame& frame = dataset.frames[i];
    images[i] = cv::imread(frame.image_path.string(), cv::IMREAD_COLOR);
    if (images[i].empty()) {
      throw InputError(frame.image_path.string(), 0, "image", "cannot be read");
    }
    cv::Mat gray;
    cv::cvtColor(images[i], gray, cv::COLOR_BGR2GRAY);
    ImageFeatures& f = features[i];
    f = DetectSiftFeatures(gray, cameras[i], options.max_features);
    if (f.keypoints.size() < 50) {
      report.warnings.push_back(frame.image_path.filename().string() + ": only " +
                                std::to_string(f.keypoints.size()) + " features (textureless?)");
      LogWarning(report.warnings.back());
    }
  }
  std::vector<std::size_t> offset(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + features[i].keypoints.size();
  DisjointSets sets(offset.back());

  // Pairwise matching, checked against the known epipolar geometry.
  std::vector<double> rotation_errors, direction_errors;
  int pair_count = 0;
  int pairs_done = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j <= std::min(n - 1, i + options.pair_window); ++j) ++pair_count;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j <= std::min(n - 1, i + options.pair_window); ++j) {
      progress.Update(0.4 + 0.4 * pairs_done++ / std::max(1, pair_count), "matching");
      const ImageFeatures& a = features[i];
      const ImageFeatures& b = features[j];
      const Rigid3d cam_b_from_cam_a = world_from_cam[j].Inverse() * world_from_cam[i];
      if (j == i + 1) {
        // The front end on its own (its own, stricter matches) against the known relative pose.
        const std::vector<FeatureMatch> pose_matches =
            MatchFeatures(a, b, options.front_end.ratio_test, options.front_end.mutual);
        if (const auto estimate =
                EstimatePairPose(a, b, pose_matches, cameras[i], options.front_end)) {
          rotation_errors.push_back(RadToDeg(
              RotationAngleBetween(estimate->cam2_from_cam1.rotation, cam_b_from_cam_a.rotation)));
          const Eigen::Vector3d t_est = estimate->cam2_from_cam1.translation.normalized();
          const Eigen::Vector3d t_true = cam_b_from_cam_a.translation.normalized();
          direction_errors.push_back(BearingAngleDeg(t_est, t_true));
        } else {
          report.warnings.push_back("images " + std::to_string(i) + "-" + std::to_string(j) +
                                    ": relative pose not found from matches");
          LogWarning(report.warnings.back());
        }
      }
      // Matches for the map: the looser ratio test, then the known epipolar geometry.
      std::vector<Eigen::Vector3d> ba, bb;
      std::vector<std::pair<int, int>> pairs;
      for (const FeatureMatch& m : MatchFeatures(a, b, options.ratio_test, false)) {
        ba.push_back(a.bearings[static_cast<std::size_t>(m.index_a)]);
        bb.push_back(b.bearings[static_cast<std::size_t>(m.index_b)]);
        pairs.emplace_back(m.index_a, m.index_b);
      }
      // Epipolar distance with the known poses: the angle between the ray in b and the
      // epipolar plane of the ray in a, converted to pixels.
      const Eigen::Matrix3d r = cam_b_from_cam_a.RotationMatrix();
      const Eigen::Vector3d t = cam_b_from_cam_a.translation;
      const double max_angle = DegToRad(options.max_epipolar_px * DegreesPerPixel(cameras[j]));
      for (std::size_t m = 0; m < pairs.size(); ++m) {
        const Eigen::Vector3d normal = t.cross(r * ba[m]);
        if (normal.norm() < 1e-12) continue;
        const double sin_angle = std::abs(normal.normalized().dot(bb[m]));
        if (std::asin(std::min(1.0, sin_angle)) > max_angle) continue;
        sets.Union(offset[i] + static_cast<std::size_t>(pairs[m].first),
                   offset[j] + static_cast<std::size_t>(pairs[m].second));
      }
    }
  }

  // Tracks: observations grouped by their set; a track seen twice in one image is ambiguous.
  std::map<std::size_t, std::vector<std::pair<int, int>>> tracks;
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < features[i].keypoints.size(); ++k) {
      tracks[sets.Find(offset[i] + k)].emplace_back(i, static_cast<int>(k));
    }
  }
  progress.Update(0.85, "triangulating");
  Map map;
  std::vector<double> reprojection;
  for (auto& [root, observations] : tracks) {
    if (static_cast<int>(observations.size()) < options.min_observations) continue;
    bool ambiguous = false;
    for (std::size_t a = 1; a < observations.size(); ++a) {
      ambiguous |= observations[a].first == observations[a - 1].first;
    }
    if (ambiguous) continue;
    std::vector<std::pair<int, int>> used = observations;
    std::optional<Eigen::Vector3d> point;
    std::vector<double> errors;
    for (int attempt = 0; attempt < 2 && used.size() >= 2; ++attempt) {
      std::vector<Eigen::Vector3d> centers, rays;
      for (const auto& [image, k] : used) {
        centers.push_back(world_from_cam[image].translation);
        rays.push_back(world_from_cam[image].rotation * features[image].bearings[k]);
      }
      point = TriangulateMultipleRays(centers, rays);
      if (!point) break;
      errors.clear();
      std::vector<std::pair<int, int>> kept;
      for (const auto& [image, k] : used) {
        const auto pixel = cameras[image].Project(world_from_cam[image].Inverse() * *point);
        const cv::Point2f& observed = features[image].keypoints[k].pt;
        const double e = pixel ? (*pixel - Eigen::Vector2d(observed.x, observed.y)).norm() : 1e9;
        errors.push_back(e);
        if (e <= options.max_reprojection_px) kept.emplace_back(image, k);
      }
      if (kept.size() == used.size()) break;
      used = kept;  // drop the outlying observations and triangulate once more
      point.reset();
    }
    if (!point || static_cast<int>(used.size()) < options.min_observations) continue;
    double max_parallax = 0;
    for (std::size_t a = 0; a < used.size(); ++a) {
      for (std::size_t b = a + 1; b < used.size(); ++b) {
        max_parallax = std::max(max_parallax,
                                ParallaxAngleDeg(*point, world_from_cam[used[a].first].translation,
                                                 world_from_cam[used[b].first].translation));
      }
    }
    if (max_parallax < options.min_parallax_deg) continue;
    MapPoint p;
    p.point_in_world = *point;
    p.observations = static_cast<int>(used.size());
    const cv::Point2f& at = features[used[0].first].keypoints[used[0].second].pt;
    const cv::Mat& image = images[used[0].first];
    const cv::Vec3b c = image.at<cv::Vec3b>(std::clamp(static_cast<int>(at.y), 0, image.rows - 1),
                                            std::clamp(static_cast<int>(at.x), 0, image.cols - 1));
    p.b = c[0];
    p.g = c[1];
    p.r = c[2];
    map.points.push_back(p);
    reprojection.insert(reprojection.end(), errors.begin(), errors.end());
  }

  for (int i = 0; i < n; ++i) {
    Keyframe k;
    k.id = dataset.frames[i].index;
    k.timestamp = dataset.frames[i].timestamp;
    k.world_from_cam = world_from_cam[i];
    k.image_path = dataset.frames[i].image_path;
    k.camera = cameras[i];
    map.keyframes.push_back(k);
    FramePoseRecord record;
    record.frame_index = dataset.frames[i].index;
    record.source = PoseSource::kGiven;
    record.tracked = static_cast<int>(features[i].keypoints.size());
    report.frame_records.push_back(record);
  }
  map.bucket_size_m = options.bucket_size_m;
  map.dataset_root = dataset.root;
  if (options.flow_points) {
    report.flow_points = AddPosedMapFlowPoints(options, &map, progress.Sub(0.9, 0.99)).ToJson();
  }
  report.frames = n;
  report.keyframes = n;
  report.points = static_cast<int>(map.points.size());
  if (!reprojection.empty()) report.reprojection_median_px = Median(reprojection);
  if (!rotation_errors.empty()) {
    report.pair_rotation_error_median_deg = Median(rotation_errors);
    report.pair_translation_direction_error_median_deg = Median(direction_errors);
    report.pairs_evaluated = static_cast<int>(rotation_errors.size());
  }
  if (map.points.empty()) {
    report.warnings.push_back("no point passed triangulation");
    LogWarning(report.warnings.back());
  }
  report.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  map.provenance = {
      {"method", "posed"},
      {"dataset", dataset.root.string()},
      {"dataset_name", dataset.name},
      {"frames", n},
      {"options",
       {{"max_features", options.max_features},
        {"ratio_test", options.ratio_test},
        {"pair_window", options.pair_window},
        {"max_epipolar_px", options.max_epipolar_px},
        {"max_reprojection_px", options.max_reprojection_px},
        {"min_parallax_deg", options.min_parallax_deg},
        {"min_observations", options.min_observations},
        {"flow_points", options.flow_points ? options.flow.ToJson() : nlohmann::json(false)},
        {"flow_baseline_of_spacing", options.flow_baseline_of_spacing}}}};
  map.id = ProvenanceId(map.provenance);
  map.report = report.ToJson();
  progress.Update(1.0, "done");
  if (report_out) *report_out = std::move(report);
  return map;
}

}  // namespace viewseq
