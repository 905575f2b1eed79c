#include "engine/mapping/flow_points.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/geometry/triangulation.h"

namespace viewseq {

void FlowPointOptions::Check() const {
  CheckOption(pair_every >= 1, "pair_every", "must be at least 1");
  CheckFinite(baseline_m, "baseline_m");
  CheckOption(baseline_m > 0, "baseline_m", "must be positive");
  CheckFinite(long_baseline_m, "long_baseline_m");
  CheckOption(long_baseline_m >= 0, "long_baseline_m", "must not be negative (0 = none)");
  CheckFinite(grid_step_deg, "grid_step_deg");
  CheckOption(grid_step_deg >= 0.05 && grid_step_deg <= 30, "grid_step_deg",
              "must be in [0.05, 30]");
  CheckOption(max_round_trip_px > 0, "max_round_trip_px", "must be positive");
  CheckOption(min_parallax_deg > 0 && min_parallax_deg < 90, "min_parallax_deg",
              "must be in (0, 90)");
  CheckOption(max_ray_error_px > 0, "max_ray_error_px", "must be positive");
  CheckOption(max_distance_m > 0, "max_distance_m", "must be positive");
  CheckOption(max_latitude_deg > 0 && max_latitude_deg <= 90, "max_latitude_deg",
              "must be in (0, 90]");
}

nlohmann::json FlowPointOptions::ToJson() const {
  return {{"pair_every", pair_every},
          {"baseline_m", baseline_m},
          {"long_baseline_m", long_baseline_m},
          {"grid_step_deg", grid_step_deg},
          {"max_round_trip_px", max_round_trip_px},
          {"min_parallax_deg", min_parallax_deg},
          {"max_ray_error_px", max_ray_error_px},
          {"max_distance_m", max_distance_m},
          {"max_latitude_deg", max_latitude_deg}};
}

nlohmann::json FlowPointReport::ToJson() const {
  return {{"pairs", pairs},
          {"candidates", candidates},
          {"round_trip_failed", round_trip_failed},
          {"parallax_failed", parallax_failed},
          {"distance_failed", distance_failed},
          {"ray_error_failed", ray_error_failed},
          {"points_added", points_added},
          {"seconds", seconds}};
}

namespace {

cv::Mat ReadGrey(const std::filesystem::path& path) {
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw IoError("cannot read keyframe image '" + path.string() + "'");
  return image;
}

// The flow vector at a (sub)pixel, wrapping columns for panoramas; false outside the image.
bool FlowAt(const cv::Mat& flow, double u, double v, bool wrap, cv::Point2f* f) {
  const int x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(v));
  if (y < 0 || y >= flow.rows) return false;
  int xx = x;
  if (wrap) {
    xx = ((x % flow.cols) + flow.cols) % flow.cols;
  } else if (x < 0 || x >= flow.cols) {
    return false;
  }
  *f = flow.at<cv::Point2f>(y, xx);
  return true;
}

// Counts of one pair's grid pixels: candidates, then those dropped by the round trip, the
// parallax, the distance and the ray error.
using FlowCounts = std::array<int, 5>;

// Every pair_every-th keyframe with the first later one at least baseline_m away (and one
// at long_baseline_m), skipped when that one is 3 x the baseline away or more.
std::vector<std::pair<int, int>> FlowPairs(const std::vector<Keyframe>& keyframes,
                                           const FlowPointOptions& options) {
  std::vector<std::pair<int, int>> pairs;
  auto add_pair = [&](std::size_t k, double baseline_m) {
    for (std::size_t j = k + 1; j < keyframes.size(); ++j) {
      const double distance =
          (keyframes[j].world_from_cam.translation - keyframes[k].world_from_cam.translation)
              .norm();
      if (distance >= baseline_m) {
        if (distance < 3 * baseline_m) pairs.emplace_back(static_cast<int>(k), static_cast<int>(j));
        return;
      }
    }
  };
  for (std::size_t k = 0; k < keyframes.size(); k += static_cast<std::size_t>(options.pair_every)) {
    add_pair(k, options.baseline_m);
    if (options.long_baseline_m > 0) add_pair(k, options.long_baseline_m);
  }
  return pairs;
}

// The points of one pair: dense flow from the first image into the second and back, the grid
// pixels whose round trip closes triangulated at the keyframes' poses.
std::vector<MapPoint> PointsOfPair(const Keyframe& first, const Keyframe& second,
                                   const FlowPointOptions& options, FlowCounts* count) {
  std::vector<MapPoint> found;
  const cv::Mat a = ReadGrey(first.image_path), b = ReadGrey(second.image_path);
  if (a.size() != b.size()) return found;
  TriangulationOptions triangulation;
  triangulation.min_parallax_deg = options.min_parallax_deg;
  const Camera& camera = first.camera;
  const bool wrap = camera.model() == CameraModel::kEquirectangular;
  const Eigen::Vector3d c1 = first.world_from_cam.translation;
  const Eigen::Vector3d c2 = second.world_from_cam.translation;
  int rows_begin = 0, rows_end = a.rows;
  if (wrap) {
    const double rows_per_deg = a.rows / 180.0;
    rows_begin =
        static_cast<int>(std::ceil(a.rows / 2.0 - options.max_latitude_deg * rows_per_deg));
    rows_end = static_cast<int>(std::floor(a.rows / 2.0 + options.max_latitude_deg * rows_per_deg));
  }
  // The flow is computed on the band of rows the grid samples and a margin of a sixteenth of
  // the image's height, where tracked content can move to or come from (a 512-row panorama:
  // 320 rows instead of 512); `top` is the band's first row in the image.
  const int margin = a.rows / 16;
  const int top = std::max(0, rows_begin - margin);
  const int bottom = std::min(a.rows, rows_end + margin);
  cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  cv::Mat forward, backward;
  dis->calc(a.rowRange(top, bottom), b.rowRange(top, bottom), forward);
  dis->calc(b.rowRange(top, bottom), a.rowRange(top, bottom), backward);
  // Degrees per pixel: a panorama spans 360 degrees over its width; a pinhole camera about
  // 1 / fx radians per pixel at its centre.
  const double deg_per_px = wrap ? 360.0 / camera.width() : RadToDeg(1.0 / camera.fx());
  const int step = std::max(1, static_cast<int>(std::lround(options.grid_step_deg / deg_per_px)));
  const double max_ray_error_deg = options.max_ray_error_px * deg_per_px;
  for (int v = rows_begin + step / 2; v < rows_end; v += step) {
    for (int u = step / 2; u < a.cols; u += step) {
      ++(*count)[0];
      const cv::Point2f f = forward.at<cv::Point2f>(v - top, u);
      const double u2 = u + f.x, v2 = v + f.y;
      cv::Point2f back;
      if (!FlowAt(backward, u2, v2 - top, wrap, &back) ||
          std::hypot(u2 + back.x - u, v2 + back.y - v) > options.max_round_trip_px) {
        ++(*count)[1];
        continue;
      }
      double u2_wrapped = u2;
      if (wrap) u2_wrapped = std::fmod(std::fmod(u2, a.cols) + a.cols, a.cols);
      if (!wrap && (u2 < 0 || u2 > a.cols - 1 || v2 < 0 || v2 > a.rows - 1)) {
        ++(*count)[1];
        continue;
      }
      const Eigen::Vector3d d1 =
          first.world_from_cam.rotation * camera.Unproject(Eigen::Vector2d(u, v));
      const Eigen::Vector3d d2 =
          second.world_from_cam.rotation * second.camera.Unproject(Eigen::Vector2d(u2_wrapped, v2));
      const std::optional<TriangulatedPoint> point =
          TriangulateMidpoint({c1, d1}, {c2, d2}, triangulation);
      if (!point || point->parallax_deg < options.min_parallax_deg) {
        ++(*count)[2];
        continue;
      }
      if (point->depth1 > options.max_distance_m) {
        ++(*count)[3];
        continue;
      }
      if (AngularErrorDeg({c1, d1}, point->point) > max_ray_error_deg ||
          AngularErrorDeg({c2, d2}, point->point) > max_ray_error_deg) {
        ++(*count)[4];
        continue;
      }
      MapPoint mp;
      mp.point_in_world = point->point;
      mp.observations = 2;
      found.push_back(mp);
    }
  }
  return found;
}

}  // namespace

FlowPointReport AddFlowPoints(const FlowPointOptions& options, Map* map, const Progress& progress) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  FlowPointReport report;
  const std::vector<Keyframe>& keyframes = map->keyframes;
  const std::vector<std::pair<int, int>> pairs = FlowPairs(keyframes, options);
  report.pairs = static_cast<int>(pairs.size());
  std::vector<std::vector<MapPoint>> found(pairs.size());
  std::vector<FlowCounts> counts(pairs.size(), FlowCounts{});
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  ParallelFor(pairs.size(), [&](std::size_t p) {
    progress.ThrowIfCancelled();
    found[p] =
        PointsOfPair(keyframes[pairs[p].first], keyframes[pairs[p].second], options, &counts[p]);
    const int n = ++done;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.Update(static_cast<double>(n) / pairs.size(), "flow points");
  });
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    report.candidates += counts[p][0];
    report.round_trip_failed += counts[p][1];
    report.parallax_failed += counts[p][2];
    report.distance_failed += counts[p][3];
    report.ray_error_failed += counts[p][4];
    report.points_added += static_cast<int>(found[p].size());
    map->points.insert(map->points.end(), found[p].begin(), found[p].end());
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace viewseq
