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

namespace {

using Observation = std::pair<int, int>;  // (image, keypoint)

// The frames of a posed map: their given poses and cameras, images and features.
struct PosedFrames {
  std::vector<Rigid3d> world_from_cam;
  std::vector<Camera> cameras;
  std::vector<ImageFeatures> features;
  std::vector<cv::Mat> images;
  std::vector<std::size_t> offset;  // index of each image's first keypoint in the sets
};

void ReadGivenPoses(const Dataset& dataset, int n, PosedFrames* frames) {
  frames->world_from_cam.resize(static_cast<std::size_t>(n));
  frames->cameras.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const DatasetFrame& frame = dataset.frames[i];
    if (!frame.world_from_cam_truth) {
      throw InputError(frame.image_path.string(), 0, "pose",
                       "frame has no known pose (--posed needs a Strecha scene or "
                       "groundtruth.tum)");
    }
    frames->world_from_cam[i] = *frame.world_from_cam_truth;
    frames->cameras[i] =
        dataset.per_frame_cameras.empty() ? dataset.camera : dataset.per_frame_cameras[i];
  }
}

// Reads every image and detects its SIFT features, warning about images with few of them.
void DetectFeatures(const Dataset& dataset, int n, const PosedMapOptions& options,
                    const Progress& progress, PosedFrames* frames, MappingReport* report) {
  frames->features.resize(static_cast<std::size_t>(n));
  frames->images.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    progress.Update(0.4 * i / n, "features");
    const DatasetFrame& frame = dataset.frames[i];
    frames->images[i] = cv::imread(frame.image_path.string(), cv::IMREAD_COLOR);
    if (frames->images[i].empty()) {
      throw InputError(frame.image_path.string(), 0, "image", "cannot be read");
    }
    cv::Mat gray;
    cv::cvtColor(frames->images[i], gray, cv::COLOR_BGR2GRAY);
    ImageFeatures& f = frames->features[i];
    f = DetectSiftFeatures(gray, frames->cameras[i], options.max_features);
    if (f.keypoints.size() < 50) {
      report->warnings.push_back(frame.image_path.filename().string() + ": only " +
                                 std::to_string(f.keypoints.size()) + " features (textureless?)");
      LogWarning(report->warnings.back());
    }
  }
  frames->offset.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    frames->offset[i + 1] = frames->offset[i] + frames->features[i].keypoints.size();
  }
}

// Errors of the front end's relative poses of consecutive images against the known ones.
struct PairPoseErrors {
  std::vector<double> rotation, direction;  // degrees
};

// The front end on its own (its own, stricter matches) against the known relative pose.
void EvaluateFrontEnd(const PosedFrames& frames, int i, int j, const Rigid3d& cam_b_from_cam_a,
                      const PosedMapOptions& options, PairPoseErrors* errors,
                      MappingReport* report) {
  const ImageFeatures& a = frames.features[i];
  const ImageFeatures& b = frames.features[j];
  const std::vector<FeatureMatch> pose_matches =
      MatchFeatures(a, b, options.front_end.ratio_test, options.front_end.mutual);
  if (const auto estimate =
          EstimatePairPose(a, b, pose_matches, frames.cameras[i], options.front_end)) {
    errors->rotation.push_back(RadToDeg(
        RotationAngleBetween(estimate->cam2_from_cam1.rotation, cam_b_from_cam_a.rotation)));
    const Eigen::Vector3d t_est = estimate->cam2_from_cam1.translation.normalized();
    const Eigen::Vector3d t_true = cam_b_from_cam_a.translation.normalized();
    errors->direction.push_back(BearingAngleDeg(t_est, t_true));
  } else {
    report->warnings.push_back("images " + std::to_string(i) + "-" + std::to_string(j) +
                               ": relative pose not found from matches");
    LogWarning(report->warnings.back());
  }
}

// Matches for the map: the looser ratio test, then the known epipolar geometry. The matches
// that pass join the sets of their two observations.
void JoinEpipolarMatches(const PosedFrames& frames, int i, int j, const Rigid3d& cam_b_from_cam_a,
                         const PosedMapOptions& options, DisjointSets* sets) {
  const ImageFeatures& a = frames.features[i];
  const ImageFeatures& b = frames.features[j];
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
  const double max_angle = DegToRad(options.max_epipolar_px * DegreesPerPixel(frames.cameras[j]));
  for (std::size_t m = 0; m < pairs.size(); ++m) {
    const Eigen::Vector3d normal = t.cross(r * ba[m]);
    if (normal.norm() < 1e-12) continue;
    const double sin_angle = std::abs(normal.normalized().dot(bb[m]));
    if (std::asin(std::min(1.0, sin_angle)) > max_angle) continue;
    sets->Union(frames.offset[i] + static_cast<std::size_t>(pairs[m].first),
                frames.offset[j] + static_cast<std::size_t>(pairs[m].second));
  }
}

// Pairwise matching of each image with the next `pair_window` ones.
void MatchPairs(const PosedFrames& frames, int n, const PosedMapOptions& options,
                const Progress& progress, DisjointSets* sets, PairPoseErrors* errors,
                MappingReport* report) {
  int pair_count = 0;
  int pairs_done = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j <= std::min(n - 1, i + options.pair_window); ++j) ++pair_count;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j <= std::min(n - 1, i + options.pair_window); ++j) {
      progress.Update(0.4 + 0.4 * pairs_done++ / std::max(1, pair_count), "matching");
      const Rigid3d cam_b_from_cam_a =
          frames.world_from_cam[j].Inverse() * frames.world_from_cam[i];
      if (j == i + 1) EvaluateFrontEnd(frames, i, j, cam_b_from_cam_a, options, errors, report);
      JoinEpipolarMatches(frames, i, j, cam_b_from_cam_a, options, sets);
    }
  }
}

// Observations grouped by their set.
std::map<std::size_t, std::vector<Observation>> GroupTracks(const PosedFrames& frames, int n,
                                                            DisjointSets* sets) {
  std::map<std::size_t, std::vector<Observation>> tracks;
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < frames.features[i].keypoints.size(); ++k) {
      tracks[sets->Find(frames.offset[i] + k)].emplace_back(i, static_cast<int>(k));
    }
  }
  return tracks;
}

// Triangulates the observations in `used`, and once more without those that reproject
// farther than max_reprojection_px. Returns the point, or nullopt; `used` is left as the
// observations of the last attempt and `errors` as their reprojection errors.
std::optional<Eigen::Vector3d> TriangulateDroppingOutliers(const PosedFrames& frames,
                                                           double max_reprojection_px,
                                                           std::vector<Observation>* used,
                                                           std::vector<double>* errors) {
  std::optional<Eigen::Vector3d> point;
  for (int attempt = 0; attempt < 2 && used->size() >= 2; ++attempt) {
    std::vector<Eigen::Vector3d> centers, rays;
    for (const auto& [image, k] : *used) {
      centers.push_back(frames.world_from_cam[image].translation);
      rays.push_back(frames.world_from_cam[image].rotation * frames.features[image].bearings[k]);
    }
    point = TriangulateMultipleRays(centers, rays);
    if (!point) break;
    errors->clear();
    std::vector<Observation> kept;
    for (const auto& [image, k] : *used) {
      const auto pixel =
          frames.cameras[image].Project(frames.world_from_cam[image].Inverse() * *point);
      const cv::Point2f& observed = frames.features[image].keypoints[k].pt;
      const double e = pixel ? (*pixel - Eigen::Vector2d(observed.x, observed.y)).norm() : 1e9;
      errors->push_back(e);
      if (e <= max_reprojection_px) kept.emplace_back(image, k);
    }
    if (kept.size() == used->size()) break;
    *used = kept;  // drop the outlying observations and triangulate once more
    point.reset();
  }
  return point;
}

// The largest angle at the point between the centres of two images that see it.
double MaxParallaxDeg(const Eigen::Vector3d& point, const std::vector<Observation>& used,
                      const std::vector<Rigid3d>& world_from_cam) {
  double max_parallax = 0;
  for (std::size_t a = 0; a < used.size(); ++a) {
    for (std::size_t b = a + 1; b < used.size(); ++b) {
      max_parallax =
          std::max(max_parallax, ParallaxAngleDeg(point, world_from_cam[used[a].first].translation,
                                                  world_from_cam[used[b].first].translation));
    }
  }
  return max_parallax;
}

// Adds the point of one track to the map, with its colour in the first image that sees it,
// unless the track is ambiguous (seen twice in one image), too short or has too little
// parallax once triangulated. Keeps the reprojection errors of the points added.
void AddTrackPoint(const std::vector<Observation>& observations, const PosedFrames& frames,
                   const PosedMapOptions& options, Map* map, std::vector<double>* reprojection) {
  if (static_cast<int>(observations.size()) < options.min_observations) return;
  bool ambiguous = false;
  for (std::size_t a = 1; a < observations.size(); ++a) {
    ambiguous |= observations[a].first == observations[a - 1].first;
  }
  if (ambiguous) return;
  std::vector<Observation> used = observations;
  std::vector<double> errors;
  const std::optional<Eigen::Vector3d> point =
      TriangulateDroppingOutliers(frames, options.max_reprojection_px, &used, &errors);
  if (!point || static_cast<int>(used.size()) < options.min_observations) return;
  if (MaxParallaxDeg(*point, used, frames.world_from_cam) < options.min_parallax_deg) return;
  MapPoint p;
  p.point_in_world = *point;
  p.observations = static_cast<int>(used.size());
  const cv::Point2f& at = frames.features[used[0].first].keypoints[used[0].second].pt;
  const cv::Mat& image = frames.images[used[0].first];
  const cv::Vec3b c = image.at<cv::Vec3b>(std::clamp(static_cast<int>(at.y), 0, image.rows - 1),
                                          std::clamp(static_cast<int>(at.x), 0, image.cols - 1));
  p.b = c[0];
  p.g = c[1];
  p.r = c[2];
  map->points.push_back(p);
  reprojection->insert(reprojection->end(), errors.begin(), errors.end());
}

// Every frame becomes a keyframe at its given pose.
void AddKeyframes(const Dataset& dataset, int n, const PosedFrames& frames, Map* map,
                  MappingReport* report) {
  for (int i = 0; i < n; ++i) {
    Keyframe k;
    k.id = dataset.frames[i].index;
    k.timestamp = dataset.frames[i].timestamp;
    k.world_from_cam = frames.world_from_cam[i];
    k.image_path = dataset.frames[i].image_path;
    k.camera = frames.cameras[i];
    map->keyframes.push_back(k);
    FramePoseRecord record;
    record.frame_index = dataset.frames[i].index;
    record.source = PoseSource::kGiven;
    record.tracked = static_cast<int>(frames.features[i].keypoints.size());
    report->frame_records.push_back(record);
  }
}

void SummarizeReport(int n, const Map& map, const std::vector<double>& reprojection,
                     const PairPoseErrors& pair_errors, MappingReport* report) {
  report->frames = n;
  report->keyframes = n;
  report->points = static_cast<int>(map.points.size());
  if (!reprojection.empty()) report->reprojection_median_px = Median(reprojection);
  if (!pair_errors.rotation.empty()) {
    report->pair_rotation_error_median_deg = Median(pair_errors.rotation);
    report->pair_translation_direction_error_median_deg = Median(pair_errors.direction);
    report->pairs_evaluated = static_cast<int>(pair_errors.rotation.size());
  }
  if (map.points.empty()) {
    report->warnings.push_back("no point passed triangulation");
    LogWarning(report->warnings.back());
  }
}

nlohmann::json PosedMapProvenance(const Dataset& dataset, const PosedMapOptions& options, int n) {
  return {{"method", "posed"},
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
}

}  // namespace

Map BuildPosedMap(const Dataset& dataset, const PosedMapOptions& options, const Progress& progress,
                  MappingReport* report_out) {
  options.Check();
  const auto start_time = std::chrono::steady_clock::now();
  const int n = static_cast<int>(dataset.frames.size());
  if (n < 2) throw ComputationError("a posed map needs at least 2 images");
  PosedFrames frames;
  ReadGivenPoses(dataset, n, &frames);
  MappingReport report;
  report.method = "posed";
  report.dataset = dataset.root.string();
  report.scale_source = "given";
  report.metric_scale = true;

  // Features.
  DetectFeatures(dataset, n, options, progress, &frames, &report);
  DisjointSets sets(frames.offset.back());

  // Pairwise matching, checked against the known epipolar geometry.
  PairPoseErrors pair_errors;
  MatchPairs(frames, n, options, progress, &sets, &pair_errors, &report);

  // Tracks: observations grouped by their set; a track seen twice in one image is ambiguous.
  const auto tracks = GroupTracks(frames, n, &sets);
  progress.Update(0.85, "triangulating");
  Map map;
  std::vector<double> reprojection;
  for (const auto& [root, observations] : tracks) {
    AddTrackPoint(observations, frames, options, &map, &reprojection);
  }

  AddKeyframes(dataset, n, frames, &map, &report);
  map.bucket_size_m = options.bucket_size_m;
  map.dataset_root = dataset.root;
  if (options.flow_points) {
    report.flow_points = AddPosedMapFlowPoints(options, &map, progress.Sub(0.9, 0.99)).ToJson();
  }
  SummarizeReport(n, map, reprojection, pair_errors, &report);
  report.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  map.provenance = PosedMapProvenance(dataset, options, n);
  map.id = ProvenanceId(map.provenance);
  map.report = report.ToJson();
  progress.Update(1.0, "done");
  if (report_out) *report_out = std::move(report);
  return map;
}

}  // namespace viewseq
