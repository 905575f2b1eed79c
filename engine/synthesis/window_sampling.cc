#include "engine/synthesis/window_sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/object_class.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq::synthesis_detail {

bool IsPlainPinhole(const Camera& camera) {
  return camera.model() == CameraModel::kPinhole && !camera.HasDistortion();
}

void VirtualViewOf(const Camera& source, const Eigen::Vector3d& direction_in_source,
                   Eigen::Matrix3d* source_from_virtual, Eigen::Matrix3d* virtual_K) {
  if (source.model() == CameraModel::kPinhole) {
    *source_from_virtual = Eigen::Matrix3d::Identity();
    *virtual_K = source.K();
    return;
  }
  // Virtual camera: z towards the direction, x to the right (perpendicular to the source's
  // down axis), y down.
  const Eigen::Vector3d z = direction_in_source.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z);
  if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitX());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  source_from_virtual->col(0) = x;
  source_from_virtual->col(1) = y;
  source_from_virtual->col(2) = z;
  const double f = source.width() / (2.0 * kPi);
  *virtual_K << f, 0, 0, 0, f, 0, 0, 0, 1;
}

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double SmallAtan(double t) {
  const double s = t * t;
  return t * (1.0 - s * (1.0 / 3 - s * (1.0 / 5 - s * (1.0 / 7 - s * (1.0 / 9)))));
}

// Source positions of the rays of one window. For a panorama, relative to the window's first
// position: the longitude and latitude of a nearby ray differ from the reference's by small
// angles, whose arctangents a short series gives (within 2e-9 rad for tangents up to 0.2),
// instead of libm's atan2 and asin (a sixth of the warp); other rays (near the poles) are
// projected exactly and their longitude unwrapped to within half a turn of the reference, so u
// is continuous inside the window and may lie outside [0, width).
class WindowProjector {
 public:
  explicit WindowProjector(const Camera& source)
      : source_(source),
        equirect_(source.model() == CameraModel::kEquirectangular),
        u_per_rad_(source.width() / (2 * kPi)),
        v_per_rad_(source.height() / kPi) {}

  // False where the source cannot see the ray.
  bool Position(const Eigen::Vector3d& ray, Eigen::Vector2d* pixel) {
    if (has_reference_ && Nearby(ray, pixel)) return true;
    const auto projected = source_.Project(ray);
    if (!projected) return false;
    *pixel = *projected;
    if (!equirect_) return true;
    if (!has_reference_) {
      has_reference_ = true;
      reference_ray_ = ray;
      reference_horizontal_ = std::sqrt(ray.x() * ray.x() + ray.z() * ray.z());
      reference_pixel_ = *pixel;
      return true;
    }
    const double w = source_.width(), reference_u = reference_pixel_.x();
    while (pixel->x() - reference_u > 0.5 * w) pixel->x() -= w;
    while (pixel->x() - reference_u < -0.5 * w) pixel->x() += w;
    return true;
  }

 private:
  // False when an angle to the reference is not small or the ray is degenerate.
  bool Nearby(const Eigen::Vector3d& ray, Eigen::Vector2d* pixel) const {
    constexpr double kMaxTangent = 0.2;
    const Eigen::Vector3d& r0 = reference_ray_;
    // Longitude atan2(x, z): the angle from (z0, x0) to (z, x).
    const double lon_cross = r0.z() * ray.x() - r0.x() * ray.z();
    const double lon_dot = r0.z() * ray.z() + r0.x() * ray.x();
    // Latitude atan2(y, |(x, z)|): the angle from (h0, y0) to (h, y).
    const double horizontal = std::sqrt(ray.x() * ray.x() + ray.z() * ray.z());
    const double lat_cross = reference_horizontal_ * ray.y() - r0.y() * horizontal;
    const double lat_dot = reference_horizontal_ * horizontal + r0.y() * ray.y();
    if (!(lon_dot > 0 && std::abs(lon_cross) <= kMaxTangent * lon_dot && lat_dot > 0 &&
          std::abs(lat_cross) <= kMaxTangent * lat_dot)) {
      return false;
    }
    *pixel = reference_pixel_ + Eigen::Vector2d(SmallAtan(lon_cross / lon_dot) * u_per_rad_,
                                                SmallAtan(lat_cross / lat_dot) * v_per_rad_);
    return true;
  }

  const Camera& source_;
  const bool equirect_;
  const double u_per_rad_, v_per_rad_;
  bool has_reference_ = false;
  Eigen::Vector3d reference_ray_;
  double reference_horizontal_ = 0;
  Eigen::Vector2d reference_pixel_;
};

// Grid node offsets inside a window side of `size` pixels: 0, step, 2 step, ..., size - 1.
void GridNodes(int size, int step, std::vector<int>* nodes) {
  nodes->clear();
  for (int v = 0; v < size - 1; v += step) nodes->push_back(v);
  nodes->push_back(size - 1);
}

// A grid cell whose four nodes are valid (and mapped by the same homography): the pixels
// x_begin..x_begin+n-1 of the rows y_begin..y_last (inside the window), bilinear between the
// positions of its nodes a (top left), b (top right), c (bottom left) and d (bottom right),
// which are dx, dy pixels apart (0 for a window of one pixel column or row).
struct GridCell {
  int x_begin = 0, n = 0, y_begin = 0, y_last = 0, dx = 0, dy = 0;
  Eigen::Vector2f a, b, c, d;
};

// A cell's positions as spans of rows (the float interpolation every sink agrees with): the
// left and right edges at the row, then equal steps between them.
template <class Sink>
void CellSpans(const GridCell& cell, Sink* sink) {
  const float inv_dy = cell.dy > 0 ? 1.0f / static_cast<float>(cell.dy) : 0.0f;
  const float inv_dx = cell.dx > 0 ? 1.0f / static_cast<float>(cell.dx) : 0.0f;
  const Eigen::Vector2f left_step = (cell.c - cell.a) * inv_dy;
  const Eigen::Vector2f right_step = (cell.d - cell.b) * inv_dy;
  for (int y = cell.y_begin; y <= cell.y_last; ++y) {
    const float ty = static_cast<float>(y - cell.y_begin);
    const Eigen::Vector2f left = cell.a + ty * left_step, right = cell.b + ty * right_step;
    sink->Span(y, cell.x_begin, cell.n, left.x(), left.y(), (right.x() - left.x()) * inv_dx,
               (right.y() - left.y()) * inv_dx);
  }
}

// The positions of a window of a pinhole source without distortion.
template <class Sink>
void PinholePositions(const WindowRecord& record, Sink* sink) {
  const cv::Rect& r = record.rect;
  for (int y = 0; y < r.height; ++y) sink->Unfilled(y, 0, r.width);
  const bool per_pixel = record.rule == FillRule::kPlaneOnGround;
  for (int y = 0; y < r.height; ++y) {
    const double py = r.y + y;
    for (int x = 0; x < r.width; ++x) {
      const double px = r.x + x;
      const Eigen::Matrix3d& H = per_pixel ? HomographyAt(record, px, py) : record.homography;
      const Eigen::Vector3d q = H * Eigen::Vector3d(px, py, 1.0);
      if (q.z() <= 1e-12) continue;
      sink->Exact(y, x, Eigen::Vector2d(q.x() / q.z(), q.y() / q.z()));
    }
  }
}

// The source positions of the grid nodes (scratch->grid) and which homography mapped each
// (scratch->valid: 0 where the source cannot see the node).
void ProjectGridNodes(const WindowRecord& record, const Eigen::Matrix3d& ray_from_virtual_pixel,
                      WindowProjector* projector, WindowScratch* scratch) {
  const cv::Rect& r = record.rect;
  const std::vector<int>& nx = scratch->nx;
  const std::vector<int>& ny = scratch->ny;
  std::vector<Eigen::Vector2d>& grid = scratch->grid;
  std::vector<char>& valid = scratch->valid;
  grid.assign(nx.size() * ny.size(), Eigen::Vector2d::Zero());
  valid.assign(grid.size(), 0);
  // Ray of a pixel through the window's homography or (kPlaneOnGround) the ground's.
  const Eigen::Matrix3d ray_from_pixel = ray_from_virtual_pixel * record.homography;
  const Eigen::Matrix3d ray_from_pixel_ground = ray_from_virtual_pixel * record.ground_homography;
  const bool two_planes = record.rule == FillRule::kPlaneOnGround;
  for (std::size_t j = 0; j < ny.size(); ++j) {
    for (std::size_t i = 0; i < nx.size(); ++i) {
      const double x = r.x + nx[i], y = r.y + ny[j];
      // 1: the window's homography, 2: the ground's (kPlaneOnGround); a cell whose nodes
      // differ crosses the line where the plane meets the ground and is computed per pixel.
      const bool ground = two_planes && &HomographyAt(record, x, y) == &record.ground_homography;
      const Eigen::Vector3d ray =
          (ground ? ray_from_pixel_ground : ray_from_pixel) * Eigen::Vector3d(x, y, 1);
      Eigen::Vector2d p;
      if (!projector->Position(ray, &p)) continue;
      grid[j * nx.size() + i] = p;
      valid[j * nx.size() + i] = ground ? 2 : 1;
    }
  }
}

// The pixels x_begin..x_last of the rows y_begin..y_last projected one by one (a cell whose
// nodes are not all valid through the same homography).
template <class Sink>
void ExactCellPositions(const WindowRecord& record, const Eigen::Matrix3d& ray_from_virtual_pixel,
                        int x_begin, int x_last, int y_begin, int y_last,
                        WindowProjector* projector, Sink* sink) {
  const cv::Rect& r = record.rect;
  const int n = x_last - x_begin + 1;
  for (int y = y_begin; y <= y_last; ++y) {
    sink->Unfilled(y, x_begin, n);
    for (int x = x_begin; x <= x_last; ++x) {
      Eigen::Vector2d p;
      const double px = r.x + x, py = r.y + y;
      const Eigen::Vector3d q = HomographyAt(record, px, py) * Eigen::Vector3d(px, py, 1.0);
      if (projector->Position(ray_from_virtual_pixel * q, &p)) {
        sink->Exact(y, x, p);
      }
    }
  }
}

// The positions of a source other than a plain pinhole: rays projected at the grid nodes,
// bilinear in between.
template <class Sink>
void GridPositions(const WindowRecord& record, const Camera& source, int grid_px,
                   WindowScratch* scratch, Sink* sink) {
  const cv::Rect& r = record.rect;
  const Eigen::Matrix3d ray_from_virtual_pixel =
      record.source_from_virtual * record.virtual_K.inverse();
  const int step = std::max(1, grid_px);
  std::vector<int>& nx = scratch->nx;
  std::vector<int>& ny = scratch->ny;
  GridNodes(r.width, step, &nx);
  GridNodes(r.height, step, &ny);
  WindowProjector projector(source);
  ProjectGridNodes(record, ray_from_virtual_pixel, &projector, scratch);
  const std::vector<Eigen::Vector2d>& grid = scratch->grid;
  const std::vector<char>& valid = scratch->valid;
  // Each pixel belongs to one cell: cells cover [begin, end) of their nodes, the last cell of
  // a row or column also its end node (a window of one pixel: a single degenerate cell).
  const std::size_t cells_y = std::max<std::size_t>(ny.size(), 2) - 1;
  const std::size_t cells_x = std::max<std::size_t>(nx.size(), 2) - 1;
  for (std::size_t j = 0; j < cells_y; ++j) {
    const std::size_t j1 = std::min(j + 1, ny.size() - 1);
    const int y_begin = ny[j], y_node_end = ny[j1];
    const int y_last = j + 1 == cells_y ? y_node_end : y_node_end - 1;
    for (std::size_t i = 0; i < cells_x; ++i) {
      const std::size_t i1 = std::min(i + 1, nx.size() - 1);
      const int x_begin = nx[i], x_node_end = nx[i1];
      const int x_last = i + 1 == cells_x ? x_node_end : x_node_end - 1;
      const int n = x_last - x_begin + 1;
      const std::size_t a = j * nx.size() + i, b = j * nx.size() + i1, c = j1 * nx.size() + i,
                        d = j1 * nx.size() + i1;
      const bool all_valid =
          valid[a] && valid[a] == valid[b] && valid[a] == valid[c] && valid[a] == valid[d];
      if (!all_valid) {
        ExactCellPositions(record, ray_from_virtual_pixel, x_begin, x_last, y_begin, y_last,
                           &projector, sink);
        continue;
      }
      GridCell cell;
      cell.x_begin = x_begin;
      cell.n = n;
      cell.y_begin = y_begin;
      cell.y_last = y_last;
      cell.dx = x_node_end - x_begin;
      cell.dy = y_node_end - y_begin;
      cell.a = grid[a].cast<float>();
      cell.b = grid[b].cast<float>();
      cell.c = grid[c].cast<float>();
      cell.d = grid[d].cast<float>();
      sink->Cell(cell);
    }
  }
}

// The positions of a window go to a sink (x, y inside the window): Unfilled(y, x, n) for the
// pixels x..x+n-1 of row y that may stay without a position, Exact(y, x, p) for one exact
// position (after Unfilled for that pixel), Cell(cell) for the pixels of a grid cell with
// valid nodes (at least as exact as CellSpans). Each pixel is written once (besides Exact
// after Unfilled).
template <class Sink>
void WindowPositions(const WindowRecord& record, const Camera& source, int grid_px,
                     WindowScratch* scratch, Sink* sink) {
  const cv::Rect& r = record.rect;
  if (r.area() == 0) return;
  if (record.source_keyframe < 0 || record.rule == FillRule::kUnfilled) {
    for (int y = 0; y < r.height; ++y) sink->Unfilled(y, 0, r.width);
    return;
  }
  if (IsPlainPinhole(source)) {
    // The homography per pixel.
    PinholePositions(record, sink);
    return;
  }
  GridPositions(record, source, grid_px, scratch, sink);
}

// Float positions (NaN where there is none), row-major over the window.
struct PositionSink {
  Eigen::Vector2f* out;
  int width;
  void Unfilled(int y, int x, int n) {
    std::fill_n(out + y * width + x, n, Eigen::Vector2f(kNaN, kNaN));
  }
  void Exact(int y, int x, const Eigen::Vector2d& p) { out[y * width + x] = p.cast<float>(); }
  void Cell(const GridCell& cell) { CellSpans(cell, this); }
  void Span(int y, int x, int n, float u, float v, float du, float dv) {
    Eigen::Vector2f* o = out + y * width + x;
    for (int k = 0; k < n; ++k) {
      o[k] = Eigen::Vector2f(u + static_cast<float>(k) * du, v + static_cast<float>(k) * dv);
    }
  }
};

// The remap map of a window, from the same positions: fixed point (CV_16SC2 pixel + CV_16UC1
// 1/32 fractions, as cv::convertMaps makes them), u wrapped (equirectangular) or clamped,
// v clamped (bilinear between a border pixel and its replica reads the border pixel, so the
// clamped position gives the same value), pixels outside the source marked and mapped to
// (0, 0). Optionally the clamped float positions for the nearest-neighbour labels. Pointers
// to the window's top-left entry of buffers with rows of `stride` entries.
struct MapSink {
  bool equirect = false;
  int w = 0, h = 0;
  int stride = 0;
  std::int32_t* xy = nullptr;  // x | y << 16
  std::uint16_t* fraction = nullptr;
  std::uint8_t* outside = nullptr;
  Eigen::Vector2f* label_uv = nullptr;
  int outside_count = 0;

  static constexpr int kBits = 5;  // INTER_BITS of cv::remap
  static constexpr int kTab = 1 << kBits;

  void Unfilled(int y, int x, int n) {
    const int i = y * stride + x;
    std::fill_n(xy + i, n, 0);
    std::fill_n(fraction + i, n, std::uint16_t{0});
    std::fill_n(outside + i, n, std::uint8_t{1});
    outside_count += n;
  }
  // Entry i at (u, v); false when outside the source (nothing written).
  bool Store(int i, float u, float v) {
    const float fw = static_cast<float>(w), fh = static_cast<float>(h);
    bool inside = v >= -0.5f && v <= fh - 0.5f;  // false for NaN
    if (!equirect) inside = inside && u >= -0.5f && u <= fw - 0.5f;
    if (!inside) return false;
    v = std::min(std::max(v, 0.0f), fh - 1);
    if (!equirect) u = std::min(std::max(u, 0.0f), fw - 1);
    const int X = cvRound(u * static_cast<float>(kTab)), Y = cvRound(v * static_cast<float>(kTab));
    int ix = X >> kBits;
    const int iy = Y >> kBits;
    if (equirect) ix = ix < 0 ? ix + w : (ix >= w ? ix - w : ix);
    xy[i] = static_cast<std::int32_t>(static_cast<std::uint32_t>(iy) << 16 |
                                      (static_cast<std::uint32_t>(ix) & 0xffffu));
    fraction[i] = static_cast<std::uint16_t>((Y & (kTab - 1)) << kBits | (X & (kTab - 1)));
    outside[i] = 0;
    if (label_uv) label_uv[i] = Eigen::Vector2f(u, v);
    return true;
  }
#if CV_SIMD128
  // Vector constants, set by Init.
  struct Constants {
    cv::v_float32x4 lane, four, zero, low, u_high, v_high, u_last, v_last, tab;
    cv::v_int32x4 width, izero, mask, low16;
  } c;
  // Outside flags of four pixels from the sign mask of "inside" (bit l: pixel l inside).
  static constexpr std::uint32_t kOutside[16] = {0x01010101, 0x01010100, 0x01010001, 0x01010000,
                                                 0x01000101, 0x01000100, 0x01000001, 0x01000000,
                                                 0x00010101, 0x00010100, 0x00010001, 0x00010000,
                                                 0x00000101, 0x00000100, 0x00000001, 0x00000000};
  static constexpr int kOutsideCount[16] = {4, 3, 3, 2, 3, 2, 2, 1, 3, 2, 2, 1, 2, 1, 1, 0};

  // Store for four pixels: pixel and fraction indices, the sign mask of "inside" and the
  // clamped u, v (labels). Pixels outside the source keep their (clamped, in-range) indices:
  // cv::remap reads something harmless there and the pixels are overwritten afterwards.
  void Quad(cv::v_float32x4 u, cv::v_float32x4 v, cv::v_int32x4* ix_out, cv::v_int32x4* iy_out,
            cv::v_int32x4* frac, int* inside_bits, cv::v_float32x4* u_out,
            cv::v_float32x4* v_out) const {
    cv::v_float32x4 inside = (v >= c.low) & (v <= c.v_high);
    if (!equirect) inside = inside & (u >= c.low) & (u <= c.u_high);
    v = cv::v_min(cv::v_max(v, c.zero), c.v_last);
    if (!equirect) u = cv::v_min(cv::v_max(u, c.zero), c.u_last);
    const cv::v_int32x4 X = cv::v_round(u * c.tab), Y = cv::v_round(v * c.tab);
    cv::v_int32x4 ix = X >> kBits;
    if (equirect) {
      ix = ix + (c.width & (ix < c.izero));
      ix = ix - (c.width & (ix >= c.width));
    }
    *ix_out = ix;
    *iy_out = Y >> kBits;
    *frac = ((Y & c.mask) << kBits) | (X & c.mask);
    *inside_bits = cv::v_signmask(inside);
    *u_out = u;
    *v_out = v;
  }
#endif

  void Init(bool equirect_source, int width, int height) {
    equirect = equirect_source;
    w = width;
    h = height;
#if CV_SIMD128
    c.lane = cv::v_float32x4(0, 1, 2, 3);
    c.four = cv::v_setall_f32(4);
    c.zero = cv::v_setzero_f32();
    c.low = cv::v_setall_f32(-0.5f);
    c.u_high = cv::v_setall_f32(static_cast<float>(w) - 0.5f);
    c.v_high = cv::v_setall_f32(static_cast<float>(h) - 0.5f);
    c.u_last = cv::v_setall_f32(static_cast<float>(w - 1));
    c.v_last = cv::v_setall_f32(static_cast<float>(h - 1));
    c.tab = cv::v_setall_f32(static_cast<float>(kTab));
    c.width = cv::v_setall_s32(w);
    c.izero = cv::v_setzero_s32();
    c.mask = cv::v_setall_s32(kTab - 1);
    c.low16 = cv::v_setall_s32(0xffff);
#endif
  }

  // A cell whose positions all lie inside the source and away from its border (v, and for
  // other sources than panoramas u, within [0, last pixel]; a panorama's u within one turn of
  // its image once shifted by whole turns; bilinear positions lie within the range of the
  // nodes') needs no inside test, clamping or wrapping: its fixed-point positions are stepped
  // in integers with kStepBits more bits (2^-15 px; the steps' rounding adds up to at most
  // 2e-3 px over a cell of 16x16 pixels). Other cells go span by span.
  static constexpr int kStepBits = 10;
  void Cell(const GridCell& cell) {
    const float u_min = std::min({cell.a.x(), cell.b.x(), cell.c.x(), cell.d.x()});
    const float u_max = std::max({cell.a.x(), cell.b.x(), cell.c.x(), cell.d.x()});
    const float v_min = std::min({cell.a.y(), cell.b.y(), cell.c.y(), cell.d.y()});
    const float v_max = std::max({cell.a.y(), cell.b.y(), cell.c.y(), cell.d.y()});
    double shift = 0;
    bool inside = v_min >= 0.0f && v_max <= static_cast<float>(h - 1);
    if (equirect) {
      if (u_min < 0.0f || u_min >= static_cast<float>(w)) {
        shift = -static_cast<double>(w) * std::floor(static_cast<double>(u_min) / w);
      }
      // Below w - 1/64, so that the rounded pixel stays inside the image.
      inside = inside && u_max + shift <= w - 0.05;
    } else {
      inside = inside && u_min >= 0.0f && u_max <= static_cast<float>(w - 1);
    }
    if (!inside || cell.n > 64 || cell.y_last - cell.y_begin > 64) {
      CellSpans(cell, this);
      return;
    }
    // Position (x, y) of the cell = row start + x * row step, both linear in y.
    constexpr double kScale = kTab << kStepBits;
    const double inv_dx = cell.dx > 0 ? 1.0 / cell.dx : 0.0;
    const double inv_dy = cell.dy > 0 ? 1.0 / cell.dy : 0.0;
    const Eigen::Vector2d a = cell.a.cast<double>(), b = cell.b.cast<double>(),
                          c = cell.c.cast<double>(), d = cell.d.cast<double>();
    const Eigen::Vector2d row_start_step = (c - a) * inv_dy;
    const Eigen::Vector2d row_step = (b - a) * inv_dx;
    const Eigen::Vector2d row_step_step = ((d - b) - (c - a)) * (inv_dx * inv_dy);
    constexpr std::int32_t kHalf = 1 << (kStepBits - 1);
    std::int32_t U = cvRound((a.x() + shift) * kScale) + kHalf;
    std::int32_t V = cvRound(a.y() * kScale) + kHalf;
    const std::int32_t dU = cvRound(row_start_step.x() * kScale);
    const std::int32_t dV = cvRound(row_start_step.y() * kScale);
    std::int32_t SU = cvRound(row_step.x() * kScale), SV = cvRound(row_step.y() * kScale);
    const std::int32_t dSU = cvRound(row_step_step.x() * kScale);
    const std::int32_t dSV = cvRound(row_step_step.y() * kScale);
    for (int y = cell.y_begin; y <= cell.y_last; ++y) {
      FixedPointRow(y * stride + cell.x_begin, cell.n, U, V, SU, SV);
      U += dU;
      V += dV;
      SU += dSU;
      SV += dSV;
    }
    if (label_uv) {
      // The float positions of CellSpans, so that labels do not depend on the path.
      const float inv_dy_f = cell.dy > 0 ? 1.0f / static_cast<float>(cell.dy) : 0.0f;
      const float inv_dx_f = cell.dx > 0 ? 1.0f / static_cast<float>(cell.dx) : 0.0f;
      const Eigen::Vector2f left_step = (cell.c - cell.a) * inv_dy_f;
      const Eigen::Vector2f right_step = (cell.d - cell.b) * inv_dy_f;
      for (int y = cell.y_begin; y <= cell.y_last; ++y) {
        const float ty = static_cast<float>(y - cell.y_begin);
        const Eigen::Vector2f left = cell.a + ty * left_step, right = cell.b + ty * right_step;
        const Eigen::Vector2f step = (right - left) * inv_dx_f;
        Eigen::Vector2f* out = label_uv + y * stride + cell.x_begin;
        for (int k = 0; k < cell.n; ++k) {
          const float kf = static_cast<float>(k);
          out[k] = Eigen::Vector2f(left.x() + kf * step.x(), left.y() + kf * step.y());
        }
      }
    }
  }
  // Entries i..i+n-1 at the fixed-point positions (U + k SU, V + k SV) >> kStepBits, all
  // inside the source.
  void FixedPointRow(int i, int n, std::int32_t U, std::int32_t V, std::int32_t SU,
                     std::int32_t SV) {
    int k = 0;
#if CV_SIMD128
    const cv::v_int32x4 mask = cv::v_setall_s32(kTab - 1);
    const cv::v_int32x4 step_u = cv::v_setall_s32(4 * SU), step_v = cv::v_setall_s32(4 * SV);
    cv::v_int32x4 X0(U, U + SU, U + 2 * SU, U + 3 * SU), Y0(V, V + SV, V + 2 * SV, V + 3 * SV);
    for (; k + 8 <= n; k += 8) {
      const cv::v_int32x4 X1 = X0 + step_u, Y1 = Y0 + step_v;
      const cv::v_int32x4 x0 = X0 >> kStepBits, y0 = Y0 >> kStepBits;
      const cv::v_int32x4 x1 = X1 >> kStepBits, y1 = Y1 >> kStepBits;
      cv::v_int16x8 xy_low, xy_high;
      cv::v_zip(cv::v_pack(x0 >> kBits, x1 >> kBits), cv::v_pack(y0 >> kBits, y1 >> kBits), xy_low,
                xy_high);
      cv::v_store(reinterpret_cast<short*>(xy + i + k), xy_low);
      cv::v_store(reinterpret_cast<short*>(xy + i + k + 4), xy_high);
      const cv::v_int32x4 fraction0 = ((y0 & mask) << kBits) | (x0 & mask);
      const cv::v_int32x4 fraction1 = ((y1 & mask) << kBits) | (x1 & mask);
      cv::v_store(fraction + i + k, cv::v_pack_u(fraction0, fraction1));
      X0 = X1 + step_u;
      Y0 = Y1 + step_v;
    }
#endif
    for (; k < n; ++k) {
      const std::int32_t X = (U + k * SU) >> kStepBits, Y = (V + k * SV) >> kStepBits;
      xy[i + k] = static_cast<std::int32_t>(static_cast<std::uint32_t>(Y >> kBits) << 16 |
                                            (static_cast<std::uint32_t>(X >> kBits) & 0xffffu));
      fraction[i + k] = static_cast<std::uint16_t>((Y & (kTab - 1)) << kBits | (X & (kTab - 1)));
    }
    if (n == 8) {
      const std::uint64_t inside = 0;
      std::memcpy(outside + i, &inside, 8);
    } else {
      std::memset(outside + i, 0, static_cast<std::size_t>(n));
    }
  }

  void Exact(int y, int x, const Eigen::Vector2d& p) {
    if (Store(y * stride + x, static_cast<float>(p.x()), static_cast<float>(p.y()))) {
      --outside_count;
    }
  }
  void Span(int y, int x, int n, float u0, float v0, float du, float dv) {
    const int i = y * stride + x;
    int k = 0;
#if CV_SIMD128
    // Eight pixels at a time (a span of a 32-pixel window on the 8-pixel grid), exactly as
    // Store does one (no fused multiply-add either way).
    const cv::v_float32x4 vu0 = cv::v_setall_f32(u0), vv0 = cv::v_setall_f32(v0),
                          vdu = cv::v_setall_f32(du), vdv = cv::v_setall_f32(dv);
    for (; k + 8 <= n; k += 8) {
      const cv::v_float32x4 kf = cv::v_setall_f32(static_cast<float>(k)) + c.lane;
      const cv::v_float32x4 kf4 = kf + c.four;
      int bits0, bits1;
      cv::v_int32x4 ix0, iy0, frac0, ix1, iy1, frac1;
      cv::v_float32x4 u0v, v0v, u1v, v1v;
      Quad(vu0 + kf * vdu, vv0 + kf * vdv, &ix0, &iy0, &frac0, &bits0, &u0v, &v0v);
      Quad(vu0 + kf4 * vdu, vv0 + kf4 * vdv, &ix1, &iy1, &frac1, &bits1, &u1v, &v1v);
      cv::v_int16x8 xy_low, xy_high;
      cv::v_zip(cv::v_pack(ix0, ix1), cv::v_pack(iy0, iy1), xy_low, xy_high);
      cv::v_store(reinterpret_cast<short*>(xy + i + k), xy_low);
      cv::v_store(reinterpret_cast<short*>(xy + i + k + 4), xy_high);
      cv::v_store(fraction + i + k, cv::v_pack_u(frac0, frac1));
      std::memcpy(outside + i + k, &kOutside[bits0], 4);
      std::memcpy(outside + i + k + 4, &kOutside[bits1], 4);
      outside_count += kOutsideCount[bits0] + kOutsideCount[bits1];
      if (label_uv) {
        cv::v_store_interleave(label_uv[i + k].data(), u0v, v0v);
        cv::v_store_interleave(label_uv[i + k + 4].data(), u1v, v1v);
      }
    }
    for (; k + 4 <= n; k += 4) {
      const cv::v_float32x4 kf = cv::v_setall_f32(static_cast<float>(k)) + c.lane;
      int bits;
      cv::v_int32x4 ix, iy, frac;
      cv::v_float32x4 u, v;
      Quad(vu0 + kf * vdu, vv0 + kf * vdv, &ix, &iy, &frac, &bits, &u, &v);
      cv::v_store(xy + i + k, (iy << 16) | (ix & c.low16));
      cv::v_store_low(fraction + i + k, cv::v_pack_u(frac, frac));
      std::memcpy(outside + i + k, &kOutside[bits], 4);
      outside_count += kOutsideCount[bits];
      if (label_uv) cv::v_store_interleave(label_uv[i + k].data(), u, v);
    }
#endif
    for (; k < n; ++k) {
      const float kf = static_cast<float>(k);
      if (!Store(i + k, u0 + kf * du, v0 + kf * dv)) {
        xy[i + k] = 0;
        fraction[i + k] = 0;
        outside[i + k] = 1;
        ++outside_count;
      }
    }
  }
};

}  // namespace

void ComputeSamplePositions(const WindowRecord& record, const Camera& source, int grid_px,
                            std::vector<Eigen::Vector2f>* positions) {
  WindowScratch scratch;
  ComputeSamplePositions(record, source, grid_px, &scratch);
  positions->swap(scratch.positions);
}

void ComputeSamplePositions(const WindowRecord& record, const Camera& source, int grid_px,
                            WindowScratch* scratch) {
  scratch->positions.assign(static_cast<std::size_t>(record.rect.area()),
                            Eigen::Vector2f(kNaN, kNaN));
  PositionSink sink{scratch->positions.data(), record.rect.width};
  WindowPositions(record, source, grid_px, scratch, &sink);
}

ViewWarper::ViewWarper(int unfilled_gray, cv::Mat* image, cv::Mat* labels)
    : unfilled_gray_(unfilled_gray),
      image_(image),
      labels_(labels && !labels->empty() ? labels : nullptr) {}

namespace {

// Nearest label: the lower pixel below half a pixel, the higher one from half a pixel on (p is
// inside the source, v clamped; a panorama's u wraps around).
std::uint8_t NearestLabel(const cv::Mat& labels, const Eigen::Vector2f& p, bool equirect) {
  const int w = labels.cols, h = labels.rows;
  const float fu = std::floor(p.x()), fv = std::floor(p.y());
  int lx = static_cast<int>(fu) + (p.x() - fu >= 0.5f ? 1 : 0);
  const int ly = std::min(static_cast<int>(fv) + (p.y() - fv >= 0.5f ? 1 : 0), h - 1);
  if (equirect) lx = ((lx % w) + w) % w;
  return labels.ptr<std::uint8_t>(ly)[std::min(lx, w - 1)];
}

}  // namespace

void ViewWarper::StartBand(int width, int height, bool with_labels) {
  band_width_ = width;
  const std::size_t entries = static_cast<std::size_t>(width) * height;
  if (xy_.size() < entries) {
    xy_.resize(entries);
    fraction_.resize(entries);
    outside_.resize(entries);
  }
  if (with_labels && label_uv_.size() < entries) label_uv_.resize(entries);
}

int ViewWarper::MapWindow(const WindowRecord& record, const Camera& source, int grid_px,
                          const cv::Mat& source_image, bool with_labels, int offset) {
  MapSink sink;
  sink.Init(source.model() == CameraModel::kEquirectangular, source_image.cols, source_image.rows);
  sink.stride = band_width_;
  sink.xy = xy_.data() + offset;
  sink.fraction = fraction_.data() + offset;
  sink.outside = outside_.data() + offset;
  sink.label_uv = with_labels ? label_uv_.data() + offset : nullptr;
  WindowPositions(record, source, grid_px, &scratch_, &sink);
  return sink.outside_count;
}

int ViewWarper::Warp(const WindowRecord& record, const Camera& source, int grid_px,
                     const cv::Mat& source_image, const cv::Mat& source_labels) {
  const cv::Rect& rect = record.rect;
  if (rect.area() == 0) return 0;
  const bool equirect = source.model() == CameraModel::kEquirectangular;
  const bool with_labels = labels_ && !source_labels.empty();
  // Does the window continue the run (same band, next to it, same source)?
  const bool continues = run_.width > 0 && rect.y == run_.y && rect.height == run_.height &&
                         rect.x == run_.x + run_.width && source_image.data == run_source_.data &&
                         source_image.size() == run_source_.size() && equirect == run_equirect_ &&
                         rect.br().x - run_.x <= band_width_;
  if (!continues) {
    Flush();
    // A band as wide as the image from the window on (windows of a row tile it row-major).
    StartBand(std::max(image_->cols - rect.x, rect.width), rect.height, with_labels);
    run_ = cv::Rect(rect.x, rect.y, 0, rect.height);
    run_source_ = source_image;
    run_equirect_ = equirect;
    run_outside_ = 0;
  }
  const int offset = rect.x - run_.x;
  const int outside = MapWindow(record, source, grid_px, source_image, with_labels, offset);
  run_.width = rect.br().x - run_.x;
  run_outside_ += outside;
  if (with_labels) {
    for (int y = 0; y < rect.height; ++y) {
      std::uint8_t* out_label = labels_->ptr<std::uint8_t>(rect.y + y) + rect.x;
      const std::size_t row = static_cast<std::size_t>(y) * band_width_ + offset;
      for (int x = 0; x < rect.width; ++x) {
        out_label[x] = outside_[row + x]
                           ? static_cast<std::uint8_t>(ObjectClass::kVoid)
                           : NearestLabel(source_labels, label_uv_[row + x], equirect);
      }
    }
  }
  return outside;
}

int ViewWarper::OutsidePixels(const WindowRecord& record, const Camera& source, int grid_px,
                              const cv::Mat& source_image, std::vector<char>* outside) {
  Flush();
  const cv::Rect& rect = record.rect;
  StartBand(rect.width, rect.height, false);
  const int count = MapWindow(record, source, grid_px, source_image, false, 0);
  outside->assign(outside_.begin(), outside_.begin() + rect.area());
  return count;
}

int ViewWarper::WarpMasked(const WindowRecord& record, const Camera& source, int grid_px,
                           const cv::Mat& source_image, const cv::Mat& source_labels,
                           std::vector<char>* wanted) {
  Flush();
  const cv::Rect& rect = record.rect;
  if (rect.area() == 0) return 0;
  const bool equirect = source.model() == CameraModel::kEquirectangular;
  const bool with_labels = labels_ && !source_labels.empty();
  StartBand(rect.width, rect.height, with_labels);
  if (MapWindow(record, source, grid_px, source_image, with_labels, 0) == rect.area()) return 0;
  // The whole window into a buffer of its own, then the wanted pixels the source sees.
  window_image_.create(rect.height, rect.width, CV_8UC3);
  const cv::Mat map1(rect.height, rect.width, CV_16SC2, xy_.data());
  const cv::Mat map2(rect.height, rect.width, CV_16UC1, fraction_.data());
  cv::remap(source_image, window_image_, map1, map2, cv::INTER_LINEAR,
            equirect ? cv::BORDER_WRAP : cv::BORDER_REPLICATE);
  int filled = 0;
  for (int y = 0; y < rect.height; ++y) {
    const cv::Vec3b* sampled = window_image_.ptr<cv::Vec3b>(y);
    cv::Vec3b* out = image_->ptr<cv::Vec3b>(rect.y + y) + rect.x;
    std::uint8_t* out_label =
        with_labels ? labels_->ptr<std::uint8_t>(rect.y + y) + rect.x : nullptr;
    for (int x = 0; x < rect.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * rect.width + x;
      if (!(*wanted)[i] || outside_[i]) continue;
      out[x] = sampled[x];
      if (out_label) out_label[x] = NearestLabel(source_labels, label_uv_[i], equirect);
      (*wanted)[i] = 0;
      ++filled;
    }
  }
  return filled;
}

void ViewWarper::Flush() {
  if (run_.width <= 0) return;
  const cv::Rect run = run_;
  run_.width = 0;
  const std::size_t step_xy = static_cast<std::size_t>(band_width_) * sizeof(std::int32_t);
  const std::size_t step_fraction = static_cast<std::size_t>(band_width_) * sizeof(std::uint16_t);
  if (run_outside_ < run.area()) {
    const cv::Mat map1(run.height, run.width, CV_16SC2, xy_.data(), step_xy);
    const cv::Mat map2(run.height, run.width, CV_16UC1, fraction_.data(), step_fraction);
    cv::Mat out = (*image_)(run);
    cv::remap(run_source_, out, map1, map2, cv::INTER_LINEAR,
              run_equirect_ ? cv::BORDER_WRAP : cv::BORDER_REPLICATE);
  }
  if (run_outside_ > 0) {
    const std::uint8_t gray = static_cast<std::uint8_t>(unfilled_gray_);
    for (int y = 0; y < run.height; ++y) {
      cv::Vec3b* out = image_->ptr<cv::Vec3b>(run.y + y) + run.x;
      const std::uint8_t* outside = outside_.data() + static_cast<std::size_t>(y) * band_width_;
      for (int x = 0; x < run.width; ++x) {
        if (outside[x]) out[x] = cv::Vec3b(gray, gray, gray);
      }
    }
  }
  run_outside_ = 0;
  run_source_ = cv::Mat();
}

std::vector<cv::Rect> WindowGrid(int width, int height, int window_px) {
  std::vector<cv::Rect> rects;
  for (int y = 0; y < height; y += window_px) {
    for (int x = 0; x < width; x += window_px) {
      rects.emplace_back(x, y, std::min(window_px, width - x), std::min(window_px, height - y));
    }
  }
  return rects;
}

}  // namespace viewseq::synthesis_detail
