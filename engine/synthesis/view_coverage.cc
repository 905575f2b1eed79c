#include "engine/synthesis/view_coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Keyframe centres at least `spacing_m` apart along the sequence (a 0.3 m keyframe spacing
// would otherwise fill the candidate list with one stretch of road).
std::vector<Eigen::Vector3d> ThinnedCentres(const std::vector<Keyframe>& keyframes,
                                            double spacing_m) {
  std::vector<Eigen::Vector3d> centres;
  for (const Keyframe& k : keyframes) {
    const Eigen::Vector3d c = k.world_from_cam.translation;
    if (!centres.empty() && (c - centres.back()).norm() < spacing_m) continue;
    centres.push_back(c);
  }
  return centres;
}

double MedianHeight(const std::vector<Keyframe>& keyframes) {
  std::vector<double> z;
  for (const Keyframe& k : keyframes) z.push_back(k.world_from_cam.translation.z());
  if (z.empty()) return 0;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

// 1 up to `good`, 0 from `max` on, linear in between.
double Ramp(double value, double good, double max) {
  if (value <= good) return 1;
  if (value >= max) return 0;
  return (max - value) / (max - good);
}

// The prism around the segment from a to b with a square cross-section of half width w, from
// `skip_m` after a to `skip_m` before b.
Frustum SegmentPrism(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w, double skip_m) {
  const Eigen::Vector3d d = (b - a).normalized();
  Eigen::Vector3d u = d.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 1e-9) u = d.unitOrthogonal();
  u.normalize();
  const Eigen::Vector3d v = u.cross(d);
  Frustum f;
  auto plane = [&](const Eigen::Vector3d& n, const Eigen::Vector3d& through) {
    f.planes.push_back(Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(through)));
  };
  plane(d, a + skip_m * d);
  plane(-d, b - skip_m * d);
  plane(u, a - w * u);
  plane(-u, a + w * u);
  plane(v, a - w * v);
  plane(-v, a + w * v);
  return f;
}

// The candidate sources: the `source_candidates` thinned keyframe centres nearest to the
// viewpoint, without those whose segment to it holds `line_of_sight_block_points` map points.
std::vector<Eigen::Vector3d> SourcesInSight(const std::vector<Eigen::Vector3d>& centres,
                                            const BucketIndex& index,
                                            const Eigen::Vector3d& viewpoint,
                                            const ViewCoverageOptions& options) {
  std::vector<std::pair<double, int>> by_distance;
  by_distance.reserve(centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i) {
    by_distance.emplace_back((centres[i] - viewpoint).squaredNorm(), static_cast<int>(i));
  }
  const std::size_t n = std::min<std::size_t>(by_distance.size(), options.source_candidates);
  std::partial_sort(by_distance.begin(), by_distance.begin() + n, by_distance.end());
  std::vector<Eigen::Vector3d> candidates;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& k = centres[by_distance[i].second];
    const int block = options.line_of_sight_block_points;
    if (block > 0 && (k - viewpoint).norm() > 1.0 &&
        index.CountInside(SegmentPrism(viewpoint, k, options.line_of_sight_half_width_m, 0.5),
                          block) >= block) {
      continue;
    }
    candidates.push_back(k);
  }
  return candidates;
}

struct SourceFit {
  double score = 0;
  double angle_deg = 0;
  double distance_ratio = 0;
};

// The candidate that sees `patch` best from in front of its plane (the synthesizer's
// condition: the plane faces the view along `axis`); none when no candidate is in front.
std::optional<SourceFit> BestSource(const std::vector<Eigen::Vector3d>& candidates,
                                    const Eigen::Vector3d& patch, const Eigen::Vector3d& viewpoint,
                                    const Eigen::Vector3d& axis,
                                    const ViewCoverageOptions& options) {
  const double view_distance = std::max(1e-6, (patch - viewpoint).norm());
  const Eigen::Vector3d view_ray = (patch - viewpoint) / view_distance;
  std::optional<SourceFit> best;
  for (const Eigen::Vector3d& k : candidates) {
    if ((patch - k).dot(axis) <= 0) continue;
    const double distance = (patch - k).norm();
    SourceFit fit;
    fit.angle_deg =
        std::acos(std::clamp(view_ray.dot((patch - k) / distance), -1.0, 1.0)) * kRadToDeg;
    fit.distance_ratio = distance / view_distance;
    fit.score = Ramp(fit.angle_deg, options.good_angle_deg, options.max_angle_deg) *
                Ramp(fit.distance_ratio, options.good_distance_ratio, options.max_distance_ratio);
    if (!best || fit.score > best->score) best = fit;
  }
  return best;
}

}  // namespace

void ViewCoverageOptions::Check() const {
  CheckOption(headings >= 1 && headings <= 64, "headings", "must be in [1, 64]");
  CheckFinite(good_angle_deg, "good_angle_deg");
  CheckFinite(max_angle_deg, "max_angle_deg");
  CheckOption(good_angle_deg >= 0 && good_angle_deg < max_angle_deg, "good_angle_deg",
              "must be in [0, max_angle_deg)");
  CheckOption(max_angle_deg <= 180, "max_angle_deg", "must be at most 180");
  CheckFinite(good_distance_ratio, "good_distance_ratio");
  CheckFinite(max_distance_ratio, "max_distance_ratio");
  CheckOption(good_distance_ratio >= 1 && good_distance_ratio < max_distance_ratio,
              "good_distance_ratio", "must be in [1, max_distance_ratio)");
  CheckFinite(line_of_sight_half_width_m, "line_of_sight_half_width_m");
  CheckOption(line_of_sight_half_width_m > 0, "line_of_sight_half_width_m", "must be positive");
  CheckOption(line_of_sight_block_points >= 0, "line_of_sight_block_points",
              "must not be negative");
  CheckOption(depth_quantile >= 0 && depth_quantile <= 1, "depth_quantile", "must be in [0, 1]");
  CheckFinite(keyframe_spacing_m, "keyframe_spacing_m");
  CheckOption(keyframe_spacing_m >= 0, "keyframe_spacing_m", "must not be negative");
  CheckOption(source_candidates >= 1, "source_candidates", "must be at least 1");
  CheckOption(std::isnan(height_m) || std::isfinite(height_m), "height_m",
              "must be finite (or NaN: the keyframes' median)");
}

void CoverageGridOptions::Check() const {
  CheckFinite(cell_m, "cell_m");
  CheckOption(cell_m > 0, "cell_m", "must be positive");
  CheckFinite(margin_m, "margin_m");
  CheckOption(margin_m >= 0, "margin_m", "must not be negative");
  CheckOption(max_cells >= 1, "max_cells", "must be at least 1");
}

ViewCoveragePredictor::ViewCoveragePredictor(const ViewSynthesizer& synthesizer,
                                             const ViewCoverageOptions& options)
    : synthesizer_(synthesizer), options_(options) {
  options_.Check();
  height_m_ =
      std::isnan(options_.height_m) ? MedianHeight(synthesizer.keyframes()) : options_.height_m;
  centres_ = ThinnedCentres(synthesizer.keyframes(), options_.keyframe_spacing_m);
}

ViewCoverageSample ViewCoveragePredictor::At(const Eigen::Vector2d& point_on_ground) const {
  const SynthesisOptions& so = synthesizer_.options();
  const Camera& camera = so.camera;
  const int window_px = so.window_px;
  const int cols = (camera.width() + window_px - 1) / window_px;
  const int rows = (camera.height() + window_px - 1) / window_px;
  const Eigen::Vector3d viewpoint(point_on_ground.x(), point_on_ground.y(), height_m_);

  const std::vector<Eigen::Vector3d> candidates =
      SourcesInSight(centres_, synthesizer_.index(), viewpoint, options_);

  const Eigen::Matrix3d K_inv = camera.K().inverse();
  std::vector<std::vector<float>> depths(static_cast<std::size_t>(cols * rows));
  double score_sum = 0, with_points = 0, with_source = 0, angle_sum = 0, ratio_sum = 0;
  for (int h = 0; h < options_.headings; ++h) {
    const double heading = 2 * 3.14159265358979323846 * h / options_.headings;
    const Rigid3d world_from_cam = WorldFromCamFromHeading(viewpoint, heading);
    const Rigid3d cam_from_world = world_from_cam.Inverse();
    const Frustum frustum = Frustum::ForView(camera, world_from_cam, so.near_m, so.far_m);
    for (auto& d : depths) d.clear();
    // The window of a point as BucketIndex::BinIntoWindows bins it.
    for (const int i : synthesizer_.index().Query(frustum)) {
      const Eigen::Vector3d p = cam_from_world * synthesizer_.index().points()[i];
      const std::optional<Eigen::Vector2d> uv = camera.Project(p);
      if (!uv) continue;
      const int c =
          std::clamp(static_cast<int>(std::floor((uv->x() + 0.5) / window_px)), 0, cols - 1);
      const int r =
          std::clamp(static_cast<int>(std::floor((uv->y() + 0.5) / window_px)), 0, rows - 1);
      depths[r * cols + c].push_back(static_cast<float>(p.z()));
    }
    const Eigen::Vector3d axis = world_from_cam.rotation * Eigen::Vector3d::UnitZ();
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        std::vector<float>& d = depths[r * cols + c];
        if (static_cast<int>(d.size()) < so.min_points_per_window) continue;
        const std::size_t q = std::min(
            d.size() - 1, static_cast<std::size_t>(options_.depth_quantile * (d.size() - 1) + 0.5));
        std::nth_element(d.begin(), d.begin() + q, d.end());
        const double depth = d[q];
        // The window's centre pixel (the last row and column may be narrower).
        const double u = 0.5 * (c * window_px + std::min(camera.width(), (c + 1) * window_px));
        const double v = 0.5 * (r * window_px + std::min(camera.height(), (r + 1) * window_px));
        const Eigen::Vector3d ray_in_cam = K_inv * Eigen::Vector3d(u - 0.5, v - 0.5, 1);
        const Eigen::Vector3d patch = world_from_cam * (ray_in_cam * depth);
        const std::optional<SourceFit> best =
            BestSource(candidates, patch, viewpoint, axis, options_);
        with_points += 1;
        if (!best) continue;
        score_sum += best->score;
        with_source += 1;
        angle_sum += best->angle_deg;
        ratio_sum += best->distance_ratio;
      }
    }
  }
  const double windows = static_cast<double>(cols * rows) * options_.headings;
  ViewCoverageSample sample;
  sample.score = score_sum / windows;
  sample.point_share = with_points / windows;
  sample.source_angle_deg = with_source > 0 ? angle_sum / with_source : 0;
  sample.source_distance_ratio = with_source > 0 ? ratio_sum / with_source : 0;
  sample.sources_in_sight = static_cast<int>(candidates.size());
  return sample;
}

double ViewCoverageGrid::ScoreAt(const Eigen::Vector2d& point_on_ground) const {
  if (empty()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d cell = (point_on_ground - origin) / cell_m;
  const long c = std::lround(cell.x()), r = std::lround(cell.y());
  if (c < 0 || r < 0 || c >= cols || r >= rows) return std::numeric_limits<double>::quiet_NaN();
  return score[static_cast<std::size_t>(r * cols + c)];
}

ViewCoverageGrid ComputeViewCoverageGrid(const ViewCoveragePredictor& predictor,
                                         const CoverageGridOptions& options,
                                         const Progress& progress) {
  options.Check();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const Keyframe& k : predictor.synthesizer().keyframes()) {
    lo = lo.cwiseMin(k.world_from_cam.translation.head<2>());
    hi = hi.cwiseMax(k.world_from_cam.translation.head<2>());
  }
  ViewCoverageGrid grid;
  grid.height_m = predictor.height_m();
  if (!std::isfinite(lo.x())) return grid;
  lo -= Eigen::Vector2d::Constant(options.margin_m);
  hi += Eigen::Vector2d::Constant(options.margin_m);
  const Eigen::Vector2d span = hi - lo;
  grid.cell_m = std::max(options.cell_m, std::sqrt(span.x() * span.y() / options.max_cells));
  grid.cols = std::max(1, static_cast<int>(std::ceil(span.x() / grid.cell_m)));
  grid.rows = std::max(1, static_cast<int>(std::ceil(span.y() / grid.cell_m)));
  while (static_cast<long>(grid.cols) * grid.rows > options.max_cells) {
    grid.cell_m *= 1.05;
    grid.cols = std::max(1, static_cast<int>(std::ceil(span.x() / grid.cell_m)));
    grid.rows = std::max(1, static_cast<int>(std::ceil(span.y() / grid.cell_m)));
  }
  grid.origin = lo + Eigen::Vector2d::Constant(grid.cell_m / 2);
  const std::size_t cells = static_cast<std::size_t>(grid.cols) * grid.rows;
  grid.score.assign(cells, 0);
  grid.point_share.assign(cells, 0);
  grid.source_angle_deg.assign(cells, 0);
  progress.Update(0, "predicting coverage");
  // Rows in chunks so that progress (and cancellation) is reported from this thread.
  const int chunk = std::max(1, grid.rows / 20);
  for (int r0 = 0; r0 < grid.rows; r0 += chunk) {
    const int r1 = std::min(grid.rows, r0 + chunk);
    ParallelFor(static_cast<std::size_t>((r1 - r0) * grid.cols), [&](std::size_t i) {
      const int r = r0 + static_cast<int>(i) / grid.cols, c = static_cast<int>(i) % grid.cols;
      const ViewCoverageSample s = predictor.At(grid.origin + Eigen::Vector2d(c, r) * grid.cell_m);
      const std::size_t at = static_cast<std::size_t>(r) * grid.cols + c;
      grid.score[at] = static_cast<float>(s.score);
      grid.point_share[at] = static_cast<float>(s.point_share);
      grid.source_angle_deg[at] = static_cast<float>(s.source_angle_deg);
    });
    progress.Update(static_cast<double>(r1) / grid.rows, "predicting coverage");
  }
  return grid;
}

std::vector<CoverageGap> FindCoverageGaps(const ViewCoverageGrid& grid,
                                          const std::vector<Eigen::Vector2d>& polyline,
                                          double min_score) {
  std::vector<CoverageGap> gaps;
  bool open = false;
  auto visit = [&](const Eigen::Vector2d& p) {
    const double s = grid.ScoreAt(p);
    const bool poor = !(s >= min_score);
    if (poor && !open) {
      gaps.push_back({p, p, s});
      open = true;
    } else if (poor) {
      gaps.back().end = p;
      if (std::isnan(s) || s < gaps.back().lowest_score) gaps.back().lowest_score = s;
    } else {
      open = false;
    }
  };
  if (polyline.size() == 1) visit(polyline[0]);
  const double step = std::max(1e-3, grid.cell_m / 2);
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const Eigen::Vector2d a = polyline[i - 1], b = polyline[i];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = i == 1 ? 0 : 1; k <= steps; ++k) visit(a + (b - a) * (double(k) / steps));
  }
  return gaps;
}

}  // namespace viewseq
