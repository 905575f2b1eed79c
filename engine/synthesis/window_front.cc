#include "engine/synthesis/window_front.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace viewseq::synthesis_detail {
namespace {

// Most bins of one window; a wider depth range is sorted instead.
constexpr int kMaxBins = 4096;

// The window of a camera-frame point, as ViewSynthesizer bins it.
struct WindowGridOf {
  double fx, fy, cx, cy;
  int window_px, cols, rows;
  int Of(const Eigen::Vector3d& pc) const {
    const int col = std::clamp(
        static_cast<int>(std::floor((fx * pc.x() / pc.z() + cx + 0.5) / window_px)), 0, cols - 1);
    const int row = std::clamp(
        static_cast<int>(std::floor((fy * pc.y() / pc.z() + cy + 0.5) / window_px)), 0, rows - 1);
    return row * cols + col;
  }
  // The same with one division: the window coordinates from the reciprocal depth (off by
  // far less than 1e-9 of a window) decide, except within 1e-7 of a window border, where
  // Of does.
  int FastOf(const Eigen::Vector3d& pc) const {
    const double inverse_depth = 1.0 / pc.z();
    const double tu = (fx * pc.x() * inverse_depth + cx + 0.5) * inverse_window;
    const double tv = (fy * pc.y() * inverse_depth + cy + 0.5) * inverse_window;
    const double fu = std::floor(tu), fv = std::floor(tv);
    constexpr double kMargin = 1e-7;
    if (!(tu - fu > kMargin && fu + 1 - tu > kMargin && tv - fv > kMargin &&
          fv + 1 - tv > kMargin && std::abs(fu) < 1e6 && std::abs(fv) < 1e6)) {
      return Of(pc);
    }
    const int col = std::clamp(static_cast<int>(fu), 0, cols - 1);
    const int row = std::clamp(static_cast<int>(fv), 0, rows - 1);
    return row * cols + col;
  }
  double inverse_window;
};

WindowGridOf GridOf(const Camera& camera, int window_px) {
  return {camera.fx(),
          camera.fy(),
          camera.cx(),
          camera.cy(),
          window_px,
          (camera.width() + window_px - 1) / window_px,
          (camera.height() + window_px - 1) / window_px,
          1.0 / window_px};
}

// ViewSynthesizer's test of a front point against the ground plane.
bool OnGround(const Eigen::Vector3f& p, const FrontSurfaceSettings& s) {
  const double off = std::abs(s.ground_normal.dot(p.cast<double>()) - s.ground_distance);
  return off < std::max(0.25, 0.03 * p.z());
}

// Whether the points of the depth range [lo, hi] (the front group) lie on the ground.
bool FrontOnGround(const Eigen::Vector3f* points, int n, float lo, float hi, std::size_t front,
                   const FrontSurfaceSettings& s) {
  std::size_t on = 0;
  for (int i = 0; i < n; ++i) {
    const float z = points[i].z();
    if (z >= lo && z <= hi && OnGround(points[i], s)) ++on;
  }
  return 4 * on >= 3 * front;
}

// The mantissa bits of a depth bin: two depths of one bin differ by a ratio below
// 1 + 2^-bits <= (1 + gap) / 2 < gap, so no group boundary falls inside a bin. -1: none fit.
int BinBits(double gap) {
  if (!(gap > 1) || !std::isfinite(gap)) return -1;
  const double bits = std::max(0.0, std::ceil(1.0 - std::log2(gap - 1.0)));
  return bits > 20 ? -1 : static_cast<int>(bits);
}

std::uint32_t BitsOf(float z) {
  std::uint32_t u;
  std::memcpy(&u, &z, sizeof u);
  return u;
}

// One window by sorting its depths (the reference, and windows of a huge depth range).
// The front group's depths are [*front_min, *front_max]: a group is a run of the sorted
// depths, and equal depths never fall on two sides of a boundary.
void FrontBySorting(const Eigen::Vector3f* points, int n, const FrontSurfaceSettings& s,
                    std::vector<float>* depths, double* plane_depth, char* on_ground,
                    float* front_min, float* front_max) {
  depths->clear();
  for (int i = 0; i < n; ++i) depths->push_back(points[i].z());
  std::sort(depths->begin(), depths->end());
  const auto [begin, end] = FrontGroupOfSorted(*depths, s.gap);
  *plane_depth = (*depths)[begin + (end - begin) / 2];
  *front_min = (*depths)[begin];
  *front_max = (*depths)[end - 1];
  if (s.check_ground) {
    *on_ground = FrontOnGround(points, n, *front_min, *front_max, end - begin, s) ? 1 : 0;
  }
}

struct Bins {
  std::vector<int> count;
  std::vector<float> min, max;
  std::vector<float> selected;
  std::vector<float> depths;
};

// Counts the depths of the window per bin (of `bin_count` bins from the bin `base`) and
// keeps each bin's smallest and largest depth.
void FillBins(const Eigen::Vector3f* points, int n, int shift, std::uint32_t base, int bin_count,
              Bins* bins) {
  bins->count.assign(bin_count, 0);
  bins->min.assign(bin_count, std::numeric_limits<float>::infinity());
  bins->max.assign(bin_count, -std::numeric_limits<float>::infinity());
  for (int i = 0; i < n; ++i) {
    const float z = points[i].z();
    const int b = static_cast<int>((BitsOf(z) >> shift) - base);
    ++bins->count[b];
    bins->min[b] = std::min(bins->min[b], z);
    bins->max[b] = std::max(bins->max[b], z);
  }
}

// The front group of a window's bins: its first and last bin and its number of points.
struct BinGroup {
  int first = -1, last = -1;
  std::size_t size = 0;
};

BinGroup FrontGroupOfBins(int n, const FrontSurfaceSettings& s, int bin_count, const Bins& bins) {
  // The groups: a boundary lies between two consecutive non-empty bins whose depths (the
  // maximum of the one, the minimum of the next: consecutive in sorted order) are more than
  // `gap` apart. As FrontGroupOfSorted: the first group of at least a quarter, else all.
  const std::size_t enough = std::max<std::size_t>(1, (static_cast<std::size_t>(n) + 3) / 4);
  int group_first = -1, group_last = -1, first_bin = -1;
  std::size_t group_size = 0;
  bool found = false;
  float previous_max = 0;
  for (int b = 0; b < bin_count; ++b) {
    if (bins.count[b] == 0) continue;
    if (first_bin < 0) first_bin = b;
    if (group_first >= 0 && bins.min[b] > s.gap * previous_max) {
      if (group_size >= enough) {
        found = true;
        break;
      }
      group_first = -1;
      group_size = 0;
    }
    if (group_first < 0) group_first = b;
    group_last = b;
    group_size += static_cast<std::size_t>(bins.count[b]);
    previous_max = bins.max[b];
  }
  if (!found && group_size < enough) {
    // No group holds a quarter: all points.
    group_first = first_bin;
    group_size = static_cast<std::size_t>(n);
    for (int b = bin_count - 1; b >= 0; --b) {
      if (bins.count[b] > 0) {
        group_last = b;
        break;
      }
    }
  }
  BinGroup group;
  group.first = group_first;
  group.last = group_last;
  group.size = group_size;
  return group;
}

// The median depth of the group: the element group.size / 2 of it, in the bin that holds it.
float MedianOfGroup(const Eigen::Vector3f* points, int n, const BinGroup& group, Bins* bins) {
  std::size_t rank = group.size / 2;
  int median_bin = group.first;
  while (rank >= static_cast<std::size_t>(bins->count[median_bin])) {
    rank -= static_cast<std::size_t>(bins->count[median_bin]);
    ++median_bin;
  }
  bins->selected.clear();
  const float lo = bins->min[median_bin], hi = bins->max[median_bin];
  for (int i = 0; i < n; ++i) {
    const float z = points[i].z();
    if (z >= lo && z <= hi) bins->selected.push_back(z);
  }
  std::nth_element(bins->selected.begin(), bins->selected.begin() + static_cast<long>(rank),
                   bins->selected.end());
  return bins->selected[rank];
}

// One window from depth bins; the same result as FrontBySorting.
void FrontByBins(const Eigen::Vector3f* points, int n, const FrontSurfaceSettings& s, int bits,
                 Bins* bins, double* plane_depth, char* on_ground, float* front_min,
                 float* front_max) {
  float zmin = points[0].z(), zmax = zmin;
  for (int i = 1; i < n; ++i) {
    zmin = std::min(zmin, points[i].z());
    zmax = std::max(zmax, points[i].z());
  }
  // Positive floats order as their bit patterns: the bin of a depth is its exponent and
  // leading `bits` mantissa bits.
  const int shift = 23 - bits;
  if (bits < 0 || !(zmin > 0) || !std::isfinite(zmax) ||
      (BitsOf(zmax) >> shift) - (BitsOf(zmin) >> shift) >= kMaxBins) {
    FrontBySorting(points, n, s, &bins->depths, plane_depth, on_ground, front_min, front_max);
    return;
  }
  const std::uint32_t base = BitsOf(zmin) >> shift;
  const int bin_count = static_cast<int>((BitsOf(zmax) >> shift) - base) + 1;
  FillBins(points, n, shift, base, bin_count, bins);
  const BinGroup group = FrontGroupOfBins(n, s, bin_count, *bins);
  *plane_depth = MedianOfGroup(points, n, group, bins);
  *front_min = bins->min[group.first];
  *front_max = bins->max[group.last];
  if (s.check_ground) {
    *on_ground = FrontOnGround(points, n, *front_min, *front_max, group.size, s) ? 1 : 0;
  }
}

void Prepare(const Camera& camera, int window_px, WindowFronts* fronts) {
  const WindowGridOf grid = GridOf(camera, window_px);
  const std::size_t windows = static_cast<std::size_t>(grid.cols) * grid.rows;
  fronts->counts.assign(windows, 0);
  fronts->plane_depth.assign(windows, std::numeric_limits<double>::quiet_NaN());
  fronts->on_ground.assign(windows, 0);
  fronts->points_in_view = 0;
  fronts->front_points.clear();
  fronts->front_begin.assign(windows + 1, 0);
}

// keep_front_points: appends the points of window w whose depth lies in [lo, hi] and closes
// the window's range (called for every window in order).
void KeepFront(const Eigen::Vector3f* points, int n, float lo, float hi, std::size_t w,
               WindowFronts* fronts) {
  for (int i = 0; i < n; ++i) {
    const float z = points[i].z();
    if (z >= lo && z <= hi) fronts->front_points.push_back(points[i]);
  }
  fronts->front_begin[w + 1] = static_cast<int>(fronts->front_points.size());
}

}  // namespace

std::pair<std::size_t, std::size_t> FrontGroupOfSorted(const std::vector<float>& depths,
                                                       double gap) {
  const std::size_t n = depths.size();
  const std::size_t enough = std::max<std::size_t>(1, (n + 3) / 4);
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    if (i == n || depths[i] > gap * depths[i - 1]) {
      if (i - begin >= enough) return {begin, i};
      begin = i;
    }
  }
  return {0, n};
}

void FrontSurfaces(const BucketIndex& index, const Frustum& frustum, const Rigid3d& cam_from_world,
                   const Camera& camera, int window_px, const FrontSurfaceSettings& settings,
                   WindowFronts* fronts) {
  Prepare(camera, window_px, fronts);
  const WindowGridOf grid = GridOf(camera, window_px);
  thread_local std::vector<std::pair<int, int>> runs;
  thread_local std::vector<int> window_of;
  thread_local std::vector<Eigen::Vector3f> in_camera, grouped;
  thread_local std::vector<int> offsets;
  thread_local Bins bins;
  index.InsideRuns(frustum, &runs);
  std::size_t total = 0;
  for (const auto& [begin, end] : runs) total += static_cast<std::size_t>(end - begin);
  window_of.resize(total);
  in_camera.resize(total);
  const std::vector<Eigen::Vector3d>& points = index.sorted_points();
  std::vector<int>& counts = fronts->counts;
  std::size_t k = 0;
  for (const auto& [begin, end] : runs) {
    for (int i = begin; i < end; ++i, ++k) {
      const Eigen::Vector3d pc = cam_from_world * points[i];
      const int w = grid.FastOf(pc);
      window_of[k] = w;
      in_camera[k] = pc.cast<float>();
      ++counts[w];
    }
  }
  fronts->points_in_view = static_cast<int>(total);
  // The points grouped by window.
  offsets.assign(counts.size() + 1, 0);
  for (std::size_t w = 0; w < counts.size(); ++w) offsets[w + 1] = offsets[w] + counts[w];
  grouped.resize(total);
  {
    thread_local std::vector<int> next;
    next.assign(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < total; ++i) grouped[next[window_of[i]]++] = in_camera[i];
  }
  const int bits = BinBits(settings.gap);
  const float none = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t w = 0; w < counts.size(); ++w) {
    float lo = none, hi = none;
    if (counts[w] > 0 && counts[w] >= settings.min_points) {
      FrontByBins(grouped.data() + offsets[w], counts[w], settings, bits, &bins,
                  &fronts->plane_depth[w], &fronts->on_ground[w], &lo, &hi);
    }
    if (settings.keep_front_points)
      KeepFront(grouped.data() + offsets[w], counts[w], lo, hi, w, fronts);
  }
}

void FrontSurfacesBySorting(const BucketIndex& index, const Frustum& frustum,
                            const Rigid3d& cam_from_world, const Camera& camera, int window_px,
                            const FrontSurfaceSettings& settings, WindowFronts* fronts) {
  Prepare(camera, window_px, fronts);
  const WindowGridOf grid = GridOf(camera, window_px);
  std::vector<std::vector<Eigen::Vector3f>> window_points(fronts->counts.size());
  const std::vector<int> inside = index.Query(frustum);
  for (int i : inside) {
    const Eigen::Vector3d pc = cam_from_world * index.points()[i];
    window_points[grid.Of(pc)].push_back(pc.cast<float>());
  }
  fronts->points_in_view = static_cast<int>(inside.size());
  std::vector<float> depths;
  const float none = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t w = 0; w < window_points.size(); ++w) {
    const int n = static_cast<int>(window_points[w].size());
    fronts->counts[w] = n;
    float lo = none, hi = none;
    if (n > 0 && n >= settings.min_points) {
      FrontBySorting(window_points[w].data(), n, settings, &depths, &fronts->plane_depth[w],
                     &fronts->on_ground[w], &lo, &hi);
    }
    if (settings.keep_front_points) KeepFront(window_points[w].data(), n, lo, hi, w, fronts);
  }
}

}  // namespace viewseq::synthesis_detail
