#include "engine/mapping/map_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/parallel.h"
#include "engine/core/statistics.h"
#include "engine/geometry/alignment.h"

namespace viewseq {
namespace {

double PathLength(const std::vector<Rigid3d>& poses) {
  double length = 0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    length += (poses[i].translation - poses[i - 1].translation).norm();
  }
  return length;
}

// For each keyframe, the map points it is the nearest keyframe to see (points in parallel).
std::vector<std::vector<std::size_t>> PointsOfNearestSeeingKeyframe(
    const Map& map, const std::vector<Rigid3d>& world_from_cam,
    const std::vector<Rigid3d>& cam_from_world) {
  constexpr std::size_t kPointsPerJob = 1024;
  std::vector<long> keyframe_of_point(map.points.size(), -1);  // -1: seen by none
  ParallelFor((map.points.size() + kPointsPerJob - 1) / kPointsPerJob, [&](std::size_t job) {
    const std::size_t end = std::min(map.points.size(), (job + 1) * kPointsPerJob);
    for (std::size_t p = job * kPointsPerJob; p < end; ++p) {
      const Eigen::Vector3d& point = map.points[p].point_in_world;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < world_from_cam.size(); ++k) {
        const double d = (world_from_cam[k].translation - point).squaredNorm();
        if (d >= best) continue;
        const std::optional<Eigen::Vector2d> pixel =
            map.keyframes[k].camera.Project(cam_from_world[k] * point);
        if (!pixel || !map.keyframes[k].camera.IsInside(*pixel)) continue;
        best = d;
        keyframe_of_point[p] = static_cast<long>(k);
      }
    }
  });
  std::vector<std::vector<std::size_t>> points_of_keyframe(map.keyframes.size());
  for (std::size_t p = 0; p < map.points.size(); ++p) {
    if (keyframe_of_point[p] >= 0) {
      points_of_keyframe[static_cast<std::size_t>(keyframe_of_point[p])].push_back(p);
    }
  }
  return points_of_keyframe;
}

struct PointDepthError {
  double percent = 0;
  double metres = 0;
};

// A point at `distance` along the ray of `pixel` against the rendered depth image.
PointDepthError ErrorAgainstDepth(const cv::Mat& depth, const Eigen::Vector2d& pixel,
                                  double distance) {
  const int u = std::clamp(static_cast<int>(std::lround(pixel.x())), 0, depth.cols - 1);
  const int v = std::clamp(static_cast<int>(std::lround(pixel.y())), 0, depth.rows - 1);
  // The nearest surface among the neighbouring pixels: at depth edges the point may sit
  // on either side, and the rounding to a pixel should not decide.
  double best_error = std::numeric_limits<double>::infinity();
  double best_depth = std::numeric_limits<double>::infinity();
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int uu = (u + du + depth.cols) % depth.cols;
      const int vv = std::clamp(v + dv, 0, depth.rows - 1);
      const double d = depth.at<float>(vv, uu);
      if (!std::isfinite(d) || d <= 0) continue;
      if (std::abs(distance - d) < best_error) {
        best_error = std::abs(distance - d);
        best_depth = d;
      }
    }
  }
  if (!std::isfinite(best_error)) return {100.0, distance};  // the ray hits sky
  return {100.0 * best_error / best_depth, best_error};
}

}  // namespace

TrajectoryFigures EvaluateTrajectory(const std::vector<Rigid3d>& estimated_world_from_cam,
                                     const std::vector<Rigid3d>& truth_world_from_cam,
                                     bool with_scale) {
  if (estimated_world_from_cam.size() != truth_world_from_cam.size()) {
    throw InputError("trajectory evaluation: " + std::to_string(estimated_world_from_cam.size()) +
                     " estimated poses for " + std::to_string(truth_world_from_cam.size()) +
                     " ground-truth poses");
  }
  if (estimated_world_from_cam.size() < 3) {
    throw InputError("trajectory evaluation needs at least 3 poses");
  }
  const TrajectoryAlignment alignment =
      AlignTrajectories(estimated_world_from_cam, truth_world_from_cam,
                        with_scale ? AlignmentKind::kSim3 : AlignmentKind::kSE3);
  TrajectoryFigures figures;
  figures.poses = static_cast<int>(truth_world_from_cam.size());
  figures.path_length_m = PathLength(truth_world_from_cam);
  figures.ate_rmse_m = alignment.ate_rmse_m;
  figures.ate_percent_of_length =
      figures.path_length_m > 0 ? 100.0 * figures.ate_rmse_m / figures.path_length_m : 0;
  // Orientation errors relative to the first frame: an alignment fitted to the positions
  // of a nearly straight run leaves the roll about the run's line undetermined.
  double sum = 0;
  for (std::size_t i = 0; i < truth_world_from_cam.size(); ++i) {
    const Eigen::Quaterniond e = estimated_world_from_cam.front().rotation.conjugate() *
                                 estimated_world_from_cam[i].rotation;
    const Eigen::Quaterniond t =
        truth_world_from_cam.front().rotation.conjugate() * truth_world_from_cam[i].rotation;
    const double angle = RadToDeg(RotationAngleBetween(e, t));
    sum += angle * angle;
  }
  figures.rotation_rmse_deg = std::sqrt(sum / static_cast<double>(truth_world_from_cam.size()));
  // Drift: the rotation error of the whole run's relative motion (first to last frame),
  // independent of the alignment.
  const Eigen::Quaterniond est = estimated_world_from_cam.front().rotation.conjugate() *
                                 estimated_world_from_cam.back().rotation;
  const Eigen::Quaterniond truth =
      truth_world_from_cam.front().rotation.conjugate() * truth_world_from_cam.back().rotation;
  const double end_error_deg = RadToDeg(RotationAngleBetween(est, truth));
  figures.rotation_drift_deg_per_100m =
      figures.path_length_m > 0 ? end_error_deg * 100.0 / figures.path_length_m : 0;
  return figures;
}

void EvaluateMapPointsAgainstDepth(const Map& map, const Dataset& dataset, MappingReport* report) {
  if (!report || map.points.empty() || map.keyframes.size() < 3) return;
  // Keyframes with their ground truth and depth.
  std::map<int, const DatasetFrame*> frames;
  for (const DatasetFrame& frame : dataset.frames) frames[frame.index] = &frame;
  std::vector<Rigid3d> estimated, truth;
  std::vector<const DatasetFrame*> keyframe_frames;
  for (const Keyframe& keyframe : map.keyframes) {
    auto it = frames.find(keyframe.id);
    if (it == frames.end() || !it->second->world_from_cam_truth || !it->second->depth_path) {
      return;
    }
    estimated.push_back(keyframe.world_from_cam);
    truth.push_back(*it->second->world_from_cam_truth);
    keyframe_frames.push_back(it->second);
  }
  // Each point is measured in the frame of its own keyframe: the estimated point in the
  // estimated camera, against the rendered depth along the same pixel's ray. This is the
  // geometry view generation uses (points relative to the image they warp), and it does not
  // depend on a global alignment, which for a nearly straight run leaves the roll about the
  // run's line undetermined. Up-to-scale maps are scaled by the Sim3 trajectory alignment.
  double scale = 1.0;
  if (!report->metric_scale) {
    scale = AlignTrajectories(estimated, truth, AlignmentKind::kSim3).truth_from_estimate.scale;
  }
  std::vector<Rigid3d> cam_from_world(estimated.size());
  for (std::size_t k = 0; k < estimated.size(); ++k) cam_from_world[k] = estimated[k].Inverse();
  const std::vector<std::vector<std::size_t>> points_of_keyframe =
      PointsOfNearestSeeingKeyframe(map, estimated, cam_from_world);
  // Keyframes in parallel (decoding a depth image costs more than its points), the errors
  // joined in keyframe order afterwards, so the medians are those of one thread.
  std::vector<std::vector<double>> percent_of(truth.size()), metres_of(truth.size());
  std::vector<char> unreadable(truth.size(), 0);
  ParallelFor(truth.size(), [&](std::size_t k) {
    if (points_of_keyframe[k].empty()) return;
    const cv::Mat depth =
        cv::imread(keyframe_frames[k]->depth_path->string(), cv::IMREAD_UNCHANGED);
    if (depth.empty() || depth.type() != CV_32FC1) {
      unreadable[k] = 1;
      return;
    }
    const Camera& camera = map.keyframes[k].camera;
    std::vector<double>& percent = percent_of[k];
    std::vector<double>& metres = metres_of[k];
    for (std::size_t p : points_of_keyframe[k]) {
      const Eigen::Vector3d in_cam = scale * (cam_from_world[k] * map.points[p].point_in_world);
      const Eigen::Vector2d pixel = *camera.Project(in_cam);
      const PointDepthError error = ErrorAgainstDepth(depth, pixel, in_cam.norm());
      percent.push_back(error.percent);
      metres.push_back(error.metres);
    }
  });
  std::vector<double> percent, metres;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (unreadable[k]) {
      LogWarning("map evaluation: depth image " + keyframe_frames[k]->depth_path->string() +
                 " unreadable or not 32-bit float; point errors not evaluated");
      return;
    }
    percent.insert(percent.end(), percent_of[k].begin(), percent_of[k].end());
    metres.insert(metres.end(), metres_of[k].begin(), metres_of[k].end());
  }
  if (percent.empty()) return;
  report->point_error_median_percent = Median(percent);
  report->point_error_median_m = Median(metres);
  report->points_evaluated = static_cast<int>(percent.size());
}

}  // namespace viewseq
