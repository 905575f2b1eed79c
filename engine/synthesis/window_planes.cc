#include "engine/synthesis/window_planes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "engine/synthesis/window_front.h"

namespace viewseq::synthesis_detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every point inside `frustum` in this camera's frame, binned by the window it projects into.
std::vector<std::vector<Eigen::Vector3f>> PointsPerWindow(
    const BucketIndex& index, const Frustum& frustum, const Rigid3d& cam_from_world,
    const Camera& camera, int window_px, std::size_t windows, int* points_in_view) {
  const int cols = (camera.width() + window_px - 1) / window_px;
  const int rows = (camera.height() + window_px - 1) / window_px;
  std::vector<std::vector<Eigen::Vector3f>> window_points(windows);
  const std::vector<int> inside = index.Query(frustum);
  for (int i : inside) {
    const Eigen::Vector3d pc = cam_from_world * index.points()[i];
    const int col =
        std::clamp(static_cast<int>(
                       std::floor((camera.fx() * pc.x() / pc.z() + camera.cx() + 0.5) / window_px)),
                   0, cols - 1);
    const int row =
        std::clamp(static_cast<int>(
                       std::floor((camera.fy() * pc.y() / pc.z() + camera.cy() + 0.5) / window_px)),
                   0, rows - 1);
    window_points[row * cols + col].push_back(pc.cast<float>());
  }
  *points_in_view = static_cast<int>(inside.size());
  return window_points;
}

// plane_fit_min_points: the plane through window w's front points, when they lie on one.
void FitWindowPlane(const SynthesisOptions& options, const Camera& camera, const cv::Rect& r,
                    std::span<const Eigen::Vector3f> front, std::size_t w, WindowPlanes* planes) {
  const Eigen::Vector3d centre_ray((r.x + 0.5 * (r.width - 1) - camera.cx()) / camera.fx(),
                                   (r.y + 0.5 * (r.height - 1) - camera.cy()) / camera.fy(), 1.0);
  Eigen::Vector3d n;
  double d = 0;
  if (FitPlane(front, options.plane_fit_min_points, centre_ray, &n, &d)) {
    planes->fitted_normal[w] = n;
    planes->fitted_distance[w] = d;
  }
}

// Plane depth, ground flag and fitted plane of window w from its own points (sorted here).
void PlaneOfWindowPoints(const SynthesisOptions& options, const Camera& camera, const cv::Rect& r,
                         const GroundInView& ground, bool planes_on_ground,
                         std::vector<Eigen::Vector3f>* points, std::size_t w,
                         WindowPlanes* planes) {
  std::sort(points->begin(), points->end(),
            [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
  std::vector<float> depths;
  for (const Eigen::Vector3f& p : *points) depths.push_back(p.z());
  auto [begin, end] = FrontGroupOfSorted(depths, options.front_surface_gap);
  if (options.window_depth == WindowDepth::kMean) {
    begin = 0;
    end = depths.size();
    double sum = 0;
    for (float z : depths) sum += z;
    planes->plane_depth[w] = sum / static_cast<double>(depths.size());
  } else {
    planes->plane_depth[w] = depths[begin + (end - begin) / 2];
  }
  const std::vector<Eigen::Vector3f> front(points->begin() + static_cast<long>(begin),
                                           points->begin() + static_cast<long>(end));
  if (planes_on_ground) {
    std::size_t on = 0;
    for (const Eigen::Vector3f& p : front) {
      const double off = std::abs(ground.normal.dot(p.cast<double>()) - ground.distance);
      on += off < std::max(0.25, 0.03 * p.z()) ? 1 : 0;
    }
    planes->front_on_ground[w] = 4 * on >= 3 * front.size();
  }
  FitWindowPlane(options, camera, r, front, w, planes);
}

// neighbour_depth_min: an empty window with that many planes among its 8 neighbours, all
// within front_surface_gap of each other, takes their median depth.
void DepthsFromNeighbours(int min_neighbours, double gap, int grid_cols, int grid_rows,
                          WindowPlanes* planes) {
  std::vector<float> around;
  for (int row = 0; row < grid_rows; ++row) {
    for (int col = 0; col < grid_cols; ++col) {
      const int w = row * grid_cols + col;
      if (std::isfinite(planes->plane_depth[w])) continue;
      around.clear();
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int r2 = row + dr, c2 = col + dc;
          if ((dr == 0 && dc == 0) || r2 < 0 || c2 < 0 || r2 >= grid_rows || c2 >= grid_cols) {
            continue;
          }
          const double d = planes->plane_depth[r2 * grid_cols + c2];
          if (std::isfinite(d)) around.push_back(static_cast<float>(d));
        }
      }
      if (static_cast<int>(around.size()) < min_neighbours) continue;
      std::sort(around.begin(), around.end());
      if (around.back() > gap * around.front()) continue;
      planes->neighbour_depth[w] = around[around.size() / 2];
    }
  }
}

// neighbour_bracket_reach: an empty window between two planes of its row (or else of its
// column), each within the reach and agreeing within front_surface_gap, takes the depth
// interpolated between them: the sparse map leaves holes inside the facades it saw.
void DepthsBetweenBrackets(int reach, double gap, int grid_cols, int grid_rows,
                           WindowPlanes* planes) {
  auto bracket = [&](int row, int col, int drow, int dcol) {
    int steps[2] = {0, 0};
    double found[2] = {kNaN, kNaN};
    for (int side = 0; side < 2; ++side) {
      const int sign = side == 0 ? -1 : 1;
      for (int k = 1; k <= reach; ++k) {
        const int r2 = row + sign * k * drow, c2 = col + sign * k * dcol;
        if (r2 < 0 || c2 < 0 || r2 >= grid_rows || c2 >= grid_cols) break;
        const double d = planes->plane_depth[r2 * grid_cols + c2];
        if (std::isfinite(d)) {
          found[side] = d;
          steps[side] = k;
          break;
        }
      }
    }
    if (!std::isfinite(found[0]) || !std::isfinite(found[1])) return kNaN;
    if (std::max(found[0], found[1]) > gap * std::min(found[0], found[1])) return kNaN;
    const double t = static_cast<double>(steps[0]) / (steps[0] + steps[1]);
    return (1 - t) * found[0] + t * found[1];
  };
  for (int row = 0; row < grid_rows; ++row) {
    for (int col = 0; col < grid_cols; ++col) {
      const int w = row * grid_cols + col;
      if (std::isfinite(planes->plane_depth[w]) || std::isfinite(planes->neighbour_depth[w])) {
        continue;
      }
      double d = bracket(row, col, 0, 1);
      if (!std::isfinite(d)) d = bracket(row, col, 1, 0);
      planes->neighbour_depth[w] = d;
    }
  }
}

}  // namespace

WindowPlanes FindWindowPlanes(const BucketIndex& index, const SynthesisOptions& options,
                              const Frustum& frustum, const Rigid3d& cam_from_world,
                              const Camera& camera, const std::vector<cv::Rect>& rects,
                              const GroundInView& ground, bool planes_on_ground) {
  const std::size_t windows = rects.size();
  const int window_px = options.window_px;
  WindowPlanes planes;
  planes.counts.assign(windows, 0);
  planes.plane_depth.assign(windows, kNaN);
  planes.neighbour_depth.assign(windows, kNaN);
  planes.fitted_normal.assign(windows, Eigen::Vector3d::UnitZ());
  planes.fitted_distance.assign(windows, kNaN);
  planes.front_on_ground.assign(windows, 0);

  // The front surface comes from the index (window_front.h), with the front points kept for
  // plane fits; plane fits on the mean depth need every window's points; the mean alone (the
  // paper's method) only their depth sums.
  const bool fronts_from_index = options.window_depth == WindowDepth::kFrontSurface;
  const bool points_needed =
      !fronts_from_index &&
      (options.window_depth == WindowDepth::kFrontSurface || options.plane_fit_min_points > 0);
  if (fronts_from_index) {
    FrontSurfaceSettings settings;
    settings.gap = options.front_surface_gap;
    settings.min_points = options.min_points_per_window;
    settings.check_ground = planes_on_ground;
    settings.ground_normal = ground.normal;
    settings.ground_distance = ground.distance;
    settings.keep_front_points = options.plane_fit_min_points > 0;
    WindowFronts fronts;
    FrontSurfaces(index, frustum, cam_from_world, camera, window_px, settings, &fronts);
    planes.counts = fronts.counts;
    planes.points_in_view = fronts.points_in_view;
    for (std::size_t w = 0; w < windows; ++w) {
      if (planes.counts[w] < options.min_points_per_window) continue;
      planes.plane_depth[w] = fronts.plane_depth[w];
      planes.front_on_ground[w] = fronts.on_ground[w];
      if (!settings.keep_front_points) continue;
      const std::span<const Eigen::Vector3f> front(fronts.front_points);
      FitWindowPlane(
          options, camera, rects[w],
          front.subspan(fronts.front_begin[w], fronts.front_begin[w + 1] - fronts.front_begin[w]),
          w, &planes);
    }
  } else if (points_needed) {
    std::vector<std::vector<Eigen::Vector3f>> window_points = PointsPerWindow(
        index, frustum, cam_from_world, camera, window_px, windows, &planes.points_in_view);
    for (std::size_t w = 0; w < windows; ++w) {
      planes.counts[w] = static_cast<int>(window_points[w].size());
      if (planes.counts[w] < options.min_points_per_window) continue;
      PlaneOfWindowPoints(options, camera, rects[w], ground, planes_on_ground, &window_points[w], w,
                          &planes);
    }
  } else {
    std::vector<double> depth_sums(windows, 0.0);
    planes.points_in_view = index.BinIntoWindows(frustum, cam_from_world, camera, window_px,
                                                 &planes.counts, &depth_sums);
    for (std::size_t w = 0; w < windows; ++w) {
      if (planes.counts[w] < options.min_points_per_window) continue;
      planes.plane_depth[w] = depth_sums[w] / planes.counts[w];
    }
  }

  const int grid_cols = (camera.width() + window_px - 1) / window_px;
  const int grid_rows = (camera.height() + window_px - 1) / window_px;
  if (options.neighbour_depth_min > 0) {
    DepthsFromNeighbours(options.neighbour_depth_min, options.front_surface_gap, grid_cols,
                         grid_rows, &planes);
  }
  if (options.neighbour_bracket_reach > 0) {
    DepthsBetweenBrackets(options.neighbour_bracket_reach, options.front_surface_gap, grid_cols,
                          grid_rows, &planes);
  }
  return planes;
}

bool FitPlane(std::span<const Eigen::Vector3f> points, int min_points, const Eigen::Vector3d& ray,
              Eigen::Vector3d* normal, double* distance) {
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

}  // namespace viewseq::synthesis_detail
