#include "engine/mapping/visual_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <sstream>
#include <unordered_map>

#include <Eigen/SVD>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/core/statistics.h"
#include "engine/mapping/map_evaluation.h"
#include "engine/mapping/map_io.h"
#include "engine/mapping/triangulation.h"

namespace viewseq {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct Track {
  std::vector<TrackObservation> observations;  // frames are positions in the processed sequence
  std::uint8_t r = 200, g = 200, b = 200;
};

// The colour of a clear blue sky and of clouds lit by it (MappingOptions::
// sky_coloured_min_rise_m).
bool IsSkyColoured(int r, int g, int b) { return b > r + 30 && b > g + 10; }

// One frame as the tracker left it: its image (empty when unreadable), its features and, per
// feature, its index in the previous frame's features (-1: detected here).
struct TrackedFrame {
  cv::Mat image;
  std::vector<TrackedFeature> features;
  std::vector<int> continued;
};

// The rotation R minimising sum |b2 - R b1|^2 (Kabsch), for frames without parallax.
Eigen::Matrix3d RotationFromBearings(const std::vector<Eigen::Vector3d>& b1,
                                     const std::vector<Eigen::Vector3d>& b2) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < b1.size(); ++i) h += b2[i] * b1[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

std::string Format(double value, int precision = 2) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(precision);
  out << value;
  return out.str();
}

// The frames to map and what the dataset gives for them.
struct SequenceRange {
  int first = 0;
  int end = 0;  // one past the last frame mapped
  int count = 0;
  bool has_odometry = false;
  bool has_truth = false;
  bool scale_from = false;  // the user's distance between two frames gives the scale
};

// The frames `options` asks for, refused where the dataset cannot be mapped from them.
SequenceRange CheckSequence(const Dataset& dataset, const MappingOptions& options) {
  SequenceRange range;
  const int total = static_cast<int>(dataset.frames.size());
  if (options.first_frame >= total) {
    throw InputError(dataset.root.string(), 0, "first_frame",
                     "is " + std::to_string(options.first_frame) + " but the dataset has " +
                         std::to_string(total) + " frames");
  }
  range.first = options.first_frame;
  range.end =
      options.max_frames > 0 ? std::min(total, options.first_frame + options.max_frames) : total;
  range.count = range.end - range.first;
  if (range.count < 2) {
    throw ComputationError("mapping needs at least 2 frames, the dataset gives " +
                           std::to_string(range.count));
  }
  for (const Camera& c : dataset.per_frame_cameras) {
    if (!(c == dataset.camera)) {
      throw InputError(dataset.root.string(), 0, "camera",
                       "frames have different cameras: visual odometry needs one camera "
                       "(use --posed for posed images)");
    }
  }
  int with_odometry = 0;
  int with_truth = 0;
  for (int k = range.first; k < range.end; ++k) {
    with_odometry += dataset.frames[k].odometry.has_value();
    with_truth += dataset.frames[k].world_from_cam_truth.has_value();
  }
  if (with_odometry != 0 && with_odometry != range.count) {
    throw InputError((dataset.root / "odometry.csv").string(), 0, "rows",
                     std::to_string(with_odometry) + " odometry rows for " +
                         std::to_string(range.count) + " images");
  }
  range.has_odometry = with_odometry == range.count;
  range.has_truth = with_truth == range.count;
  range.scale_from = options.scale_from.frame_a >= 0;
  if (range.scale_from) {
    if (range.has_odometry) {
      throw OptionsError(
          "option 'scale_from' is for sequences without odometry (this dataset's odometry gives "
          "the scale)");
    }
    for (int frame : {options.scale_from.frame_a, options.scale_from.frame_b}) {
      if (frame < range.first || frame >= range.end) {
        throw OptionsError("option 'scale_from' names frame " + std::to_string(frame) +
                           ", which is not among the frames mapped (" +
                           std::to_string(range.first) + "-" + std::to_string(range.end - 1) + ")");
      }
    }
  }
  return range;
}

// Where the map's scale comes from, in the report and as a warning when not from odometry.
void ReportScale(const SequenceRange& range, const MappingOptions& options, MappingReport* report) {
  report->metric_scale = range.has_odometry || options.user_scale_m > 0 || range.scale_from;
  report->scale_source = range.has_odometry
                             ? "odometry"
                             : (options.user_scale_m > 0 || range.scale_from ? "user" : "unit");
  if (!range.has_odometry && range.scale_from) {
    report->warnings.push_back(
        "no odometry: scale from the user's " + Format(options.scale_from.metres, 3) +
        " m between frames " + std::to_string(options.scale_from.frame_a) + " and " +
        std::to_string(options.scale_from.frame_b) + "; rotation only from vision");
    LogWarning(report->warnings.back());
  } else if (!range.has_odometry) {
    report->warnings.push_back(
        options.user_scale_m > 0
            ? "no odometry: translation of " + Format(options.user_scale_m, 3) +
                  " m per frame pair (user scale); rotation only from vision"
            : "no odometry: the trajectory and map are up to scale (unit translation per frame "
              "pair)");
    LogWarning(report->warnings.back());
  }
}

// Vehicle poses from odometry (none without it): the camera sits at camera_height_m looking
// along the yaw. Refuses a vehicle that stands still for the whole sequence.
std::vector<Rigid3d> OdometryPoses(const Dataset& dataset, const MappingOptions& options,
                                   const SequenceRange& range) {
  std::vector<Rigid3d> poses;
  if (!range.has_odometry) return poses;
  double length = 0;
  for (int k = range.first; k < range.end; ++k) {
    const OdometrySample& o = *dataset.frames[k].odometry;
    poses.push_back(
        WorldFromCamFromHeading(Eigen::Vector3d(o.x, o.y, options.camera_height_m), o.yaw));
    if (!poses.back().IsFinite()) {
      throw InputError((dataset.root / "odometry.csv").string(), k + 2, "x,y,yaw", "not finite");
    }
    if (k > range.first) {
      length += (poses.back().translation - poses[poses.size() - 2].translation).norm();
    }
  }
  if (length < std::max(options.min_step_m, 1e-6)) {
    throw ComputationError("the vehicle stands still for the whole sequence (odometry path " +
                           Format(length, 3) + " m): no baseline to triangulate");
  }
  return poses;
}

// One warning per stretch of frames without translation; a stretch starts at the frame
// before its first still pair.
void WarnAboutStillStretches(const std::vector<int>& frames, MappingReport* report) {
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    report->warnings.push_back(
        "frames " + std::to_string(frames[i] - 1) + "-" + std::to_string(frames[j]) +
        ": no translation seen (camera standing or only rotating): position kept, rotation "
        "from vision");
    LogWarning(report->warnings.back());
    i = j + 1;
  }
}

// The options as the map's provenance records them.
nlohmann::json MappingOptionsJson(const MappingOptions& options, const SequenceRange& range) {
  nlohmann::json json = {
      {"tracker",
       {{"bucket_cols", options.tracker.bucket_cols},
        {"bucket_rows", options.tracker.bucket_rows},
        {"features_per_bucket", options.tracker.features_per_bucket},
        {"max_features", options.tracker.max_features},
        {"lk_window_px", options.tracker.lk_window_px},
        {"lk_levels", options.tracker.lk_levels},
        {"forward_backward_px", options.tracker.forward_backward_px},
        {"pole_mask_deg", options.tracker.pole_mask_deg}}},
      {"ransac_threshold_deg", options.relative_pose.ransac_threshold_deg},
      {"min_inliers", options.relative_pose.min_inliers},
      {"max_rotation_disagreement_deg", options.max_rotation_disagreement_deg},
      {"min_step_m", options.min_step_m},
      {"pose_reference_frames", options.pose_reference_frames},
      {"ransac_threshold_px", options.ransac_threshold_px},
      {"max_reprojection_px", options.max_reprojection_px},
      {"user_scale_m", options.user_scale_m},
      {"camera_height_m", options.camera_height_m},
      {"planar_motion", options.planar_motion && range.has_odometry},
      {"min_track_length", options.min_track_length},
      {"sky_coloured_min_rise_m", options.sky_coloured_min_rise_m},
      {"min_parallax_deg", options.min_parallax_deg},
      {"max_reprojection_deg", options.max_reprojection_deg},
      {"max_point_distance_m", options.max_point_distance_m},
      {"keyframe_every", options.keyframe_every},
      {"first_frame", options.first_frame},
      {"max_frames", options.max_frames},
      {"flow_points", options.flow_points ? options.flow.ToJson() : nlohmann::json(false)}};
  if (range.scale_from) {
    json["scale_from"] = {{"frame_a", options.scale_from.frame_a},
                          {"frame_b", options.scale_from.frame_b},
                          {"metres", options.scale_from.metres}};
  }
  return json;
}

// Correspondences between the reference frame and this one: features whose current track
// was already observed there.
struct Correspondences {
  std::vector<Eigen::Vector3d> b1, b2;  // bearings in the reference frame and in this one
  std::vector<std::size_t> feature;     // index in the frame's features of each
};

// Tracks the sequence frame by frame: each frame's pose against its reference frame, and the
// tracks, each triangulated into a map point when it ends.
class SequenceMapper {
 public:
  SequenceMapper(const Dataset& dataset, const MappingOptions& options, const SequenceRange& range,
                 MappingReport* report)
      : dataset_(dataset),
        options_(options),
        range_(range),
        report_(*report),
        camera_(dataset.camera),
        odometry_world_from_cam_(OdometryPoses(dataset, options, range)),
        tracker_(camera_, options.tracker) {
    // Angles of one pixel at the image centre (equirectangular: everywhere on the equator).
    deg_per_px_ = camera_.model() == CameraModel::kEquirectangular
                      ? 360.0 / camera_.width()
                      : RadToDeg(std::atan(1.0 / camera_.fx()));
    relative_pose_ = options.relative_pose;
    if (options.ransac_threshold_px > 0) {
      relative_pose_.ransac_threshold_deg = options.ransac_threshold_px * deg_per_px_;
    }
    triangulation_.min_track_length = options.min_track_length;
    triangulation_.refine_with_all_observations = options.refine_points_with_all_observations;
    triangulation_.min_parallax_deg = options.min_parallax_deg;
    triangulation_.max_reprojection_deg = options.max_reprojection_px > 0
                                              ? options.max_reprojection_px * deg_per_px_
                                              : options.max_reprojection_deg;
    triangulation_.max_point_distance_m = options.max_point_distance_m;
    world_from_cam_.reserve(static_cast<std::size_t>(range.count));
  }

  // Tracks every frame, then triangulates the tracks still open.
  void TrackSequence(const Progress& progress, const MappingObserver& observer);
  // The warnings about frames the tracking could not use fully.
  void WarnAboutFrames();
  // --scale-from: the trajectory and points scaled about the first position.
  void ApplyScaleFrom();
  // The map's keyframes (every keyframe_every-th frame) and figures; the trajectory in
  // `world_from_cam`, the odometry's in `odometry_world_from_cam`.
  Map TakeMap(std::vector<Rigid3d>* world_from_cam, std::vector<Rigid3d>* odometry_world_from_cam);

 private:
  // Frame k + 1 is tracked on a second thread while the pose of frame k is estimated, and
  // frame k + 2 is read (decoded) on a third: the tracker does not depend on the poses, so its
  // calls come in the same order and return the same features as on one thread.
  std::future<cv::Mat> ReadAhead(int k) const;
  TrackedFrame TrackImage(cv::Mat image);
  void CheckImage(const TrackedFrame& tracked, const DatasetFrame& frame) const;
  Correspondences WithReference(const TrackedFrame& tracked) const;
  // The motion cam_f <- cam_reference (f > 0) and how it was found; the correspondences
  // RANSAC refused are marked in `outlier`.
  Rigid3d MotionFromReference(int k, int f, const Correspondences& pairs, FramePoseRecord* record,
                              std::vector<bool>* outlier);
  // The motion from a visual estimate: the estimate scaled by the step, or (the paper's rule)
  // the odometry's rotation where the two disagree, or rotation only without parallax.
  Rigid3d MotionFromVisualEstimate(const RelativePoseResult& visual,
                                   const std::optional<Rigid3d>& odo_cur_from_prev, double step,
                                   const Correspondences& pairs, FramePoseRecord* record) const;
  // The pose of frame f from its reference's and the motion; a new reference where needed.
  void PlaceFrame(int f, const Rigid3d& cur_from_prev, FramePoseRecord* record);
  // A feature that was an outlier of this frame pair ends its track and starts a new one
  // here (its earlier observations are still triangulated).
  void ExtendTracks(int f, const TrackedFrame& tracked, const std::vector<bool>& outlier);
  void Triangulate(const Track& track);
  Keyframe KeyframeOf(int f) const;

  const Dataset& dataset_;
  const MappingOptions& options_;
  const SequenceRange range_;
  MappingReport& report_;
  const Camera camera_;
  const std::vector<Rigid3d> odometry_world_from_cam_;
  double deg_per_px_ = 0;
  RelativePoseOptions relative_pose_;
  TrackTriangulationOptions triangulation_;
  FeatureTracker tracker_;
  std::vector<Rigid3d> world_from_cam_;
  std::vector<Eigen::Matrix3d> world_from_cam_rotation_;  // of world_from_cam_, to triangulate
  std::unordered_map<std::int64_t, Track> tracks_;
  Map map_;  // its points grow while the sequence is tracked
  Eigen::Vector3d last_step_in_prev_ = Eigen::Vector3d(0, 0, 1);
  int reference_ = 0;  // frame the current pose is estimated against
  double tracking_seconds_ = 0;
  std::vector<int> standing_frames_;
  std::vector<int> few_feature_frames_;
  std::vector<int> no_translation_frames_;  // without odometry: no parallax after rotation
};

std::future<cv::Mat> SequenceMapper::ReadAhead(int k) const {
  return std::async(std::launch::async, [path = dataset_.frames[k].image_path] {
    return cv::imread(path.string(), cv::IMREAD_COLOR);
  });
}

TrackedFrame SequenceMapper::TrackImage(cv::Mat image) {
  TrackedFrame tracked;
  tracked.image = std::move(image);
  if (tracked.image.cols != camera_.width() || tracked.image.rows != camera_.height()) {
    return tracked;  // refused by CheckImage, with the file's name
  }
  tracked.features = tracker_.Track(tracked.image, &tracked.continued);
  return tracked;
}

void SequenceMapper::CheckImage(const TrackedFrame& tracked, const DatasetFrame& frame) const {
  const cv::Mat& image = tracked.image;
  if (image.empty()) {
    throw InputError(frame.image_path.string(), 0, "image",
                     "cannot be read (missing or not an image)");
  }
  if (image.cols != camera_.width() || image.rows != camera_.height()) {
    throw InputError(frame.image_path.string(), 0, "size",
                     std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                         " differs from the camera's " + std::to_string(camera_.width()) + "x" +
                         std::to_string(camera_.height()));
  }
}

void SequenceMapper::TrackSequence(const Progress& progress, const MappingObserver& observer) {
  std::future<cv::Mat> next_image = ReadAhead(range_.first);
  auto track_next = [&](int k) {
    std::future<cv::Mat> image = std::move(next_image);
    if (k + 1 < range_.end) next_image = ReadAhead(k + 1);
    return std::async(std::launch::async, [this, image = std::move(image)]() mutable {
      return TrackImage(image.get());
    });
  };
  std::future<TrackedFrame> next_frame = track_next(range_.first);
  for (int k = range_.first; k < range_.end; ++k) {
    const int f = k - range_.first;
    progress.Update(0.85 * f / range_.count, "tracking");
    const Clock::time_point t0 = Clock::now();
    const TrackedFrame tracked = next_frame.get();
    CheckImage(tracked, dataset_.frames[k]);
    if (k + 1 < range_.end) next_frame = track_next(k + 1);
    FramePoseRecord record;
    record.frame_index = k;
    const Correspondences pairs = WithReference(tracked);
    record.tracked = static_cast<int>(pairs.b1.size());
    std::vector<bool> outlier(tracked.features.size(), false);
    if (f == 0) {
      world_from_cam_.push_back(
          range_.has_odometry
              ? odometry_world_from_cam_[0]
              : WorldFromCamFromHeading(Eigen::Vector3d(0, 0, options_.camera_height_m), 0.0));
      record.source = PoseSource::kFirst;
    } else {
      PlaceFrame(f, MotionFromReference(k, f, pairs, &record, &outlier), &record);
    }
    world_from_cam_rotation_.push_back(world_from_cam_.back().RotationMatrix());
    tracking_seconds_ += Seconds(t0, Clock::now());
    if (record.source == PoseSource::kVisual) ++report_.frames_visual;
    if (record.source == PoseSource::kOdometry || record.source == PoseSource::kOdometryRotation) {
      ++report_.frames_odometry;
    }
    ExtendTracks(f, tracked, outlier);
    report_.frame_records.push_back(record);
    if (observer.on_partial_map && (f + 1) % std::max(1, observer.every_frames) == 0) {
      Map partial;
      for (int g = 0; g <= f; g += options_.keyframe_every) {
        partial.keyframes.push_back(KeyframeOf(g));
      }
      partial.points = map_.points;
      observer.on_partial_map(partial);
    }
  }
  progress.Update(0.9, "triangulating");
  for (const auto& [id, track] : tracks_) Triangulate(track);
  tracks_.clear();
}

Correspondences SequenceMapper::WithReference(const TrackedFrame& tracked) const {
  Correspondences pairs;
  for (std::size_t i = 0; i < tracked.features.size(); ++i) {
    if (tracked.continued[i] < 0) continue;
    auto it = tracks_.find(tracked.features[i].id);
    if (it == tracks_.end()) continue;
    const std::vector<TrackObservation>& observations = it->second.observations;
    const int offset = reference_ - observations.front().frame;
    if (offset < 0 || offset >= static_cast<int>(observations.size())) continue;
    pairs.b1.push_back(observations[static_cast<std::size_t>(offset)].bearing);
    pairs.b2.push_back(camera_.Unproject(tracked.features[i].pixel));
    pairs.feature.push_back(i);
  }
  return pairs;
}

Rigid3d SequenceMapper::MotionFromReference(int k, int f, const Correspondences& pairs,
                                            FramePoseRecord* record, std::vector<bool>* outlier) {
  const bool has_odometry = range_.has_odometry;
  const std::vector<Eigen::Vector3d>& b1 = pairs.b1;
  const std::vector<Eigen::Vector3d>& b2 = pairs.b2;
  // The motion cam_k <- cam_{k-1}, from odometry when available.
  std::optional<Rigid3d> odo_cur_from_prev;
  double step = 0;
  if (has_odometry) {
    odo_cur_from_prev =
        odometry_world_from_cam_[f].Inverse() * odometry_world_from_cam_[reference_];
    step =
        (odometry_world_from_cam_[f].translation - odometry_world_from_cam_[reference_].translation)
            .norm();
  } else {
    step = (options_.user_scale_m > 0 ? options_.user_scale_m : 1.0) * (f - reference_);
  }
  // Without odometry nothing else tells a standing (or only rotating) camera from a
  // moving one: the median flow of the tracked features once the best rotation between
  // the frames is removed. Below the threshold the translation is not observable and
  // none is invented.
  std::optional<Eigen::Matrix3d> rotation_only;
  double residual_flow_px = 0;
  if (!has_odometry && b1.size() >= 8) {
    const Eigen::Matrix3d r = RotationFromBearings(b1, b2);
    std::vector<double> flow;
    flow.reserve(b1.size());
    for (std::size_t i = 0; i < b1.size(); ++i) flow.push_back(BearingAngleDeg(r * b1[i], b2[i]));
    residual_flow_px = Median(flow) / deg_per_px_;
    if (residual_flow_px < options_.min_motion_parallax_px) rotation_only = r;
  }
  Rigid3d cur_from_prev;
  const std::optional<RelativePoseResult> visual =
      (has_odometry && step < options_.min_step_m) || rotation_only
          ? std::nullopt
          : EstimateRelativePose(b1, b2, relative_pose_);
  if (visual) {
    record->inliers = static_cast<int>(visual->inliers.size());
    std::vector<bool> inlier(b1.size(), false);
    for (int i : visual->inliers) inlier[static_cast<std::size_t>(i)] = true;
    for (std::size_t i = 0; i < b1.size(); ++i) {
      if (!inlier[i]) (*outlier)[pairs.feature[i]] = true;
    }
  }
  if (record->tracked < options_.relative_pose.min_inliers * 2) few_feature_frames_.push_back(k);

  if (rotation_only) {
    cur_from_prev = Rigid3d(*rotation_only, Eigen::Vector3d::Zero());
    record->source = PoseSource::kVisual;
    record->reason = "no translation seen (standing or pure rotation; median flow " +
                     Format(residual_flow_px) + " px after rotation): position kept";
    no_translation_frames_.push_back(k);
  } else if (has_odometry && step < options_.min_step_m) {
    // Standing still: no baseline; keep the position and take the odometry's rotation.
    cur_from_prev = Rigid3d(odo_cur_from_prev->rotation, Eigen::Vector3d::Zero());
    record->source = PoseSource::kOdometry;
    record->reason = "standing still (odometry step " + Format(step, 3) + " m)";
    standing_frames_.push_back(k);
  } else if (!visual) {
    record->reason = "too few inliers (" + std::to_string(record->tracked) + " tracked)";
    if (has_odometry) {
      cur_from_prev = *odo_cur_from_prev;
      record->source = PoseSource::kOdometry;
    } else {
      // Without odometry: constant motion, with the rotation from the bearings if any.
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      if (b1.size() >= 3) r = RotationFromBearings(b1, b2);
      cur_from_prev = Rigid3d(r, -(r * last_step_in_prev_) * step);
      record->source = PoseSource::kVisual;
    }
  } else {
    cur_from_prev = MotionFromVisualEstimate(*visual, odo_cur_from_prev, step, pairs, record);
  }
  if (!cur_from_prev.IsFinite()) {
    cur_from_prev = odo_cur_from_prev ? *odo_cur_from_prev : Rigid3d();
    record->source = has_odometry ? PoseSource::kOdometry : PoseSource::kVisual;
    record->reason = "non-finite visual estimate";
  }
  return cur_from_prev;
}

Rigid3d SequenceMapper::MotionFromVisualEstimate(const RelativePoseResult& visual,
                                                 const std::optional<Rigid3d>& odo_cur_from_prev,
                                                 double step, const Correspondences& pairs,
                                                 FramePoseRecord* record) const {
  const bool has_odometry = range_.has_odometry;
  const std::vector<Eigen::Vector3d>& b1 = pairs.b1;
  const std::vector<Eigen::Vector3d>& b2 = pairs.b2;
  const Rigid3d& visual_motion = visual.cam2_from_cam1;
  const bool no_parallax =
      visual.median_parallax_deg < options_.min_motion_parallax_px * deg_per_px_;
  if (has_odometry) {
    record->visual_vs_odometry_rotation_deg =
        RadToDeg(RotationAngleBetween(visual_motion.rotation, odo_cur_from_prev->rotation));
  }
  if (no_parallax && !has_odometry) {
    // Pure rotation: the translation is unobservable; rotation only.
    record->source = PoseSource::kVisual;
    record->reason = "pure rotation (no parallax): no translation";
    return Rigid3d(RotationFromBearings(b1, b2), Eigen::Vector3d::Zero());
  }
  if (has_odometry && (no_parallax || record->visual_vs_odometry_rotation_deg >
                                          options_.max_rotation_disagreement_deg)) {
    // The paper's rule: a visual estimate far from the odometry is not trusted; the
    // odometry rotation is used, and the translation direction re-estimated with it.
    record->reason = no_parallax ? "no parallax (pure rotation?)"
                                 : "visual rotation differs from odometry by " +
                                       Format(record->visual_vs_odometry_rotation_deg) + " deg";
    const Eigen::Matrix3d r = odo_cur_from_prev->RotationMatrix();
    const std::optional<Rigid3d> with_rotation =
        no_parallax ? std::nullopt : EstimateTranslationGivenRotation(b1, b2, r, visual.inliers);
    if (with_rotation) {
      record->source = PoseSource::kOdometryRotation;
      return Rigid3d(r, with_rotation->translation.normalized() * step);
    }
    record->source = PoseSource::kOdometry;
    return *odo_cur_from_prev;
  }
  record->source = PoseSource::kVisual;
  return Rigid3d(visual_motion.rotation, visual_motion.translation * step);
}

void SequenceMapper::PlaceFrame(int f, const Rigid3d& cur_from_prev, FramePoseRecord* record) {
  const Rigid3d world_from_prev = world_from_cam_[static_cast<std::size_t>(reference_)];
  record->step_m = cur_from_prev.translation.norm();
  if (record->step_m > 0) {
    last_step_in_prev_ =
        -(cur_from_prev.RotationMatrix().transpose() * cur_from_prev.translation) / record->step_m;
  }
  Rigid3d world_from_cur = world_from_prev * cur_from_prev.Inverse();
  if (range_.has_odometry && options_.planar_motion) {
    // On the ground plane: heading and horizontal step direction from the estimate, the
    // step length kept, height and attitude those of a ground vehicle.
    Eigen::Vector2d horizontal =
        (world_from_cur.translation - world_from_prev.translation).head<2>();
    if (horizontal.norm() > 1e-9 * std::max(1.0, record->step_m)) {
      horizontal *= record->step_m / horizontal.norm();
    } else {
      horizontal.setZero();
    }
    const Eigen::Vector2d position = world_from_prev.translation.head<2>() + horizontal;
    world_from_cur = WorldFromCamFromHeading(
        Eigen::Vector3d(position.x(), position.y(), options_.camera_height_m),
        HeadingOfCamera(world_from_cur));
  }
  world_from_cam_.push_back(world_from_cur);
  // A new reference once the baseline is long enough, after a fallback, or when the
  // features shared with the reference run low.
  if (f - reference_ >= options_.pose_reference_frames || record->source != PoseSource::kVisual ||
      record->inliers < 2 * options_.relative_pose.min_inliers) {
    reference_ = f;
  }
}

void SequenceMapper::ExtendTracks(int f, const TrackedFrame& tracked,
                                  const std::vector<bool>& outlier) {
  const cv::Mat& image = tracked.image;
  std::unordered_map<std::int64_t, Track> next_tracks;
  next_tracks.reserve(tracked.features.size());
  for (std::size_t i = 0; i < tracked.features.size(); ++i) {
    const TrackedFeature& feature = tracked.features[i];
    Track track;
    auto it = tracks_.find(feature.id);
    if (it != tracks_.end() && !outlier[i]) {
      track = std::move(it->second);
      tracks_.erase(it);
    } else {
      const int u = std::clamp(static_cast<int>(std::lround(feature.pixel.x())), 0, image.cols - 1);
      const int v = std::clamp(static_cast<int>(std::lround(feature.pixel.y())), 0, image.rows - 1);
      const cv::Vec3b c = image.at<cv::Vec3b>(v, u);
      track.b = c[0];
      track.g = c[1];
      track.r = c[2];
    }
    track.observations.push_back({f, camera_.Unproject(feature.pixel)});
    next_tracks.emplace(feature.id, std::move(track));
  }
  for (const auto& [id, track] : tracks_) Triangulate(track);
  tracks_ = std::move(next_tracks);
}

// Each track is triangulated when it ends (its poses are final by then).
void SequenceMapper::Triangulate(const Track& track) {
  const std::optional<Eigen::Vector3d> position = TriangulateTrack(
      track.observations, world_from_cam_, world_from_cam_rotation_, triangulation_);
  if (!position) return;
  if (options_.sky_coloured_min_rise_m > 0 && IsSkyColoured(track.r, track.g, track.b)) {
    const int first = track.observations.front().frame;
    const double rise =
        position->z() - world_from_cam_[static_cast<std::size_t>(first)].translation.z();
    if (rise > options_.sky_coloured_min_rise_m) {
      ++report_.sky_coloured_points_dropped;
      return;
    }
  }
  MapPoint point;
  point.point_in_world = *position;
  point.r = track.r;
  point.g = track.g;
  point.b = track.b;
  point.observations = static_cast<int>(track.observations.size());
  map_.points.push_back(point);
}

Keyframe SequenceMapper::KeyframeOf(int f) const {
  const DatasetFrame& frame = dataset_.frames[range_.first + f];
  Keyframe keyframe;
  keyframe.id = frame.index;
  keyframe.timestamp = frame.timestamp;
  keyframe.world_from_cam = world_from_cam_[static_cast<std::size_t>(f)];
  keyframe.image_path = frame.image_path;
  keyframe.camera = camera_;
  return keyframe;
}

void SequenceMapper::WarnAboutFrames() {
  if (!standing_frames_.empty()) {
    report_.warnings.push_back("vehicle standing still at " +
                               std::to_string(standing_frames_.size()) +
                               " frame(s) (first: frame " + std::to_string(standing_frames_[0]) +
                               "): position kept, odometry rotation used");
    LogWarning(report_.warnings.back());
  }
  WarnAboutStillStretches(no_translation_frames_, &report_);
}

void SequenceMapper::ApplyScaleFrom() {
  const int a = options_.scale_from.frame_a - range_.first;
  const int b = options_.scale_from.frame_b - range_.first;
  const double distance = (world_from_cam_[static_cast<std::size_t>(b)].translation -
                           world_from_cam_[static_cast<std::size_t>(a)].translation)
                              .norm();
  if (!(distance > 1e-9)) {
    throw ComputationError("--scale-from: frames " + std::to_string(options_.scale_from.frame_a) +
                           " and " + std::to_string(options_.scale_from.frame_b) +
                           " are at one position (no translation seen between them); choose "
                           "frames the camera moved between");
  }
  const double scale = options_.scale_from.metres / distance;
  const Eigen::Vector3d origin = world_from_cam_.front().translation;
  for (Rigid3d& pose : world_from_cam_) {
    pose.translation = origin + scale * (pose.translation - origin);
  }
  for (MapPoint& point : map_.points) {
    point.point_in_world = origin + scale * (point.point_in_world - origin);
  }
}

Map SequenceMapper::TakeMap(std::vector<Rigid3d>* world_from_cam,
                            std::vector<Rigid3d>* odometry_world_from_cam) {
  if (!few_feature_frames_.empty()) {
    report_.warnings.push_back(std::to_string(few_feature_frames_.size()) +
                               " frame(s) with too few tracked features (textureless?), first: "
                               "frame " +
                               std::to_string(few_feature_frames_[0]));
    LogWarning(report_.warnings.back());
  }
  for (int f = 0; f < range_.count; f += options_.keyframe_every) {
    map_.keyframes.push_back(KeyframeOf(f));
  }
  map_.bucket_size_m = options_.bucket_size_m;
  map_.dataset_root = dataset_.root;
  report_.frames = range_.count;
  report_.keyframes = static_cast<int>(map_.keyframes.size());
  report_.points = static_cast<int>(map_.points.size());
  report_.tracking_seconds = tracking_seconds_;
  report_.tracking_fps = tracking_seconds_ > 0 ? (range_.count / tracking_seconds_) : 0;
  if (map_.points.empty()) {
    report_.warnings.push_back("no map point passed triangulation (no baseline or no texture)");
    LogWarning(report_.warnings.back());
  }
  *world_from_cam = std::move(world_from_cam_);
  *odometry_world_from_cam = odometry_world_from_cam_;
  return std::move(map_);
}

// The trajectories and points against the dataset's ground truth, where it has it.
void EvaluateAgainstTruth(const Dataset& dataset, const SequenceRange& range, const Map& map,
                          const std::vector<Rigid3d>& world_from_cam,
                          const std::vector<Rigid3d>& odometry_world_from_cam,
                          MappingReport* report) {
  if (!range.has_truth || range.count < 3) return;
  std::vector<Rigid3d> truth;
  for (int k = range.first; k < range.end; ++k) {
    truth.push_back(*dataset.frames[k].world_from_cam_truth);
  }
  // Evaluation needs a trajectory with extent; a run without translation has none.
  try {
    report->visual = EvaluateTrajectory(world_from_cam, truth, !report->metric_scale);
    if (range.has_odometry) {
      report->odometry = EvaluateTrajectory(odometry_world_from_cam, truth, false);
    }
    EvaluateMapPointsAgainstDepth(map, dataset, report);
  } catch (const ComputationError& e) {
    report->warnings.push_back(std::string("not evaluated against ground truth: ") + e.what());
    LogWarning(report->warnings.back());
  }
}

}  // namespace

void MappingOptions::Check() const {
  tracker.Check();
  relative_pose.Check();
  flow.Check();
  CheckOption(max_rotation_disagreement_deg > 0, "max_rotation_disagreement_deg",
              "must be positive");
  CheckOption(min_step_m >= 0, "min_step_m", "must not be negative");
  CheckOption(user_scale_m >= 0 && std::isfinite(user_scale_m), "user_scale_m",
              "must be a finite number >= 0");
  CheckFinite(camera_height_m, "camera_height_m");
  CheckOption(camera_height_m > 0, "camera_height_m", "must be positive (above the ground)");
  CheckOption(min_track_length >= 2, "min_track_length", "must be at least 2");
  CheckOption(min_parallax_deg >= 0 && min_parallax_deg < 90, "min_parallax_deg",
              "must be in [0, 90)");
  CheckOption(max_reprojection_deg > 0, "max_reprojection_deg", "must be positive");
  CheckOption(ransac_threshold_px >= 0 && ransac_threshold_px < 20, "ransac_threshold_px",
              "must be in [0, 20)");
  CheckOption(max_reprojection_px >= 0 && max_reprojection_px < 50, "max_reprojection_px",
              "must be in [0, 50)");
  CheckOption(max_point_distance_m > 0, "max_point_distance_m", "must be positive");
  CheckOption(sky_coloured_min_rise_m >= 0, "sky_coloured_min_rise_m", "must not be negative");
  CheckOption(bucket_size_m > 0, "bucket_size_m", "must be positive");
  CheckOption(min_motion_parallax_px >= 0, "min_motion_parallax_px", "must not be negative");
  if (scale_from.frame_a >= 0 || scale_from.frame_b >= 0 || scale_from.metres != 0) {
    CheckOption(scale_from.frame_a >= 0 && scale_from.frame_b >= 0, "scale_from",
                "frames must not be negative");
    CheckOption(scale_from.frame_a != scale_from.frame_b, "scale_from",
                "needs two different frames");
    CheckOption(scale_from.metres > 0 && std::isfinite(scale_from.metres), "scale_from",
                "the distance must be a positive number of metres");
    CheckOption(user_scale_m == 0, "scale_from", "cannot be combined with user_scale_m");
  }
  CheckOption(pose_reference_frames >= 1, "pose_reference_frames", "must be at least 1");
  CheckOption(keyframe_every >= 1, "keyframe_every", "must be at least 1");
  CheckOption(first_frame >= 0, "first_frame", "must not be negative");
  CheckOption(max_frames >= 0, "max_frames", "must not be negative");
}

Map BuildMapFromSequence(const Dataset& dataset, const MappingOptions& options,
                         const Progress& progress, MappingReport* report_out,
                         const MappingObserver& observer) {
  options.Check();
  const Clock::time_point start_time = Clock::now();
  MappingReport report;
  report.method = "visual_odometry";
  report.dataset = dataset.root.string();
  const SequenceRange range = CheckSequence(dataset, options);
  ReportScale(range, options, &report);

  std::vector<Rigid3d> world_from_cam, odometry_world_from_cam;
  Map map;
  {
    SequenceMapper mapper(dataset, options, range, &report);
    mapper.TrackSequence(progress, observer);
    mapper.WarnAboutFrames();
    if (range.scale_from) mapper.ApplyScaleFrom();
    map = mapper.TakeMap(&world_from_cam, &odometry_world_from_cam);
  }
  progress.Update(0.96, "evaluating");
  EvaluateAgainstTruth(dataset, range, map, world_from_cam, odometry_world_from_cam, &report);
  if (options.flow_points && !map.keyframes.empty()) {
    const FlowPointReport flow = AddFlowPoints(options.flow, &map, progress.Sub(0.97, 0.995));
    report.flow_points = flow.ToJson();
    report.points = static_cast<int>(map.points.size());
  }
  report.total_seconds = Seconds(start_time, Clock::now());
  map.provenance = {{"method", report.method},
                    {"dataset", dataset.root.string()},
                    {"dataset_name", dataset.name},
                    {"frames", range.count},
                    {"scale_source", report.scale_source},
                    {"metric_scale", report.metric_scale},
                    {"options", MappingOptionsJson(options, range)}};
  map.id = ProvenanceId(map.provenance);
  map.report = report.ToJson();
  progress.Update(1.0, "done");
  if (report_out) *report_out = std::move(report);
  return map;
}

}  // namespace viewseq
