#include "engine/synthesis/window_sampling.h"

#include <cmath>
#include <limits>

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

// Exact source position of a view pixel through the record's mapping.
bool ExactPosition(const WindowRecord& record, const Eigen::Matrix3d& ray_from_virtual_pixel,
                   const Camera& source, double x, double y, Eigen::Vector2d* pixel) {
  const Eigen::Vector3d q = HomographyAt(record, x, y) * Eigen::Vector3d(x, y, 1.0);
  const Eigen::Vector3d ray = ray_from_virtual_pixel * q;
  const auto p = source.Project(ray);
  if (!p) return false;
  *pixel = *p;
  return true;
}

}  // namespace

void ComputeSamplePositions(const WindowRecord& record, const Camera& source, int grid_px,
                            std::vector<Eigen::Vector2f>* positions) {
  const cv::Rect& r = record.rect;
  positions->assign(static_cast<std::size_t>(r.area()), Eigen::Vector2f(kNaN, kNaN));
  if (record.source_keyframe < 0 || record.rule == FillRule::kUnfilled) return;
  if (IsPlainPinhole(source)) {
    for (int y = 0; y < r.height; ++y) {
      for (int x = 0; x < r.width; ++x) {
        const Eigen::Vector3d q =
            HomographyAt(record, r.x + x, r.y + y) * Eigen::Vector3d(r.x + x, r.y + y, 1.0);
        if (q.z() <= 1e-12) continue;
        (*positions)[y * r.width + x] =
            Eigen::Vector2f(static_cast<float>(q.x() / q.z()), static_cast<float>(q.y() / q.z()));
      }
    }
    return;
  }
  const Eigen::Matrix3d ray_from_virtual_pixel =
      record.source_from_virtual * record.virtual_K.inverse();
  const bool equirect = source.model() == CameraModel::kEquirectangular;
  const int step = std::max(1, grid_px);
  // Grid node offsets inside the window: 0, step, 2 step, ..., and the last pixel.
  auto nodes = [step](int size) {
    std::vector<int> n;
    for (int v = 0; v < size - 1; v += step) n.push_back(v);
    n.push_back(size - 1);
    return n;
  };
  const std::vector<int> nx = nodes(r.width), ny = nodes(r.height);
  std::vector<Eigen::Vector2d> grid(nx.size() * ny.size());
  std::vector<char> valid(grid.size(), 0);
  double reference_u = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = 0; j < ny.size(); ++j) {
    for (std::size_t i = 0; i < nx.size(); ++i) {
      Eigen::Vector2d p;
      if (!ExactPosition(record, ray_from_virtual_pixel, source, r.x + nx[i], r.y + ny[j], &p))
        continue;
      if (equirect) {
        // Keep the longitude continuous inside the window.
        if (std::isnan(reference_u)) {
          reference_u = p.x();
        } else {
          while (p.x() - reference_u > 0.5 * source.width()) p.x() -= source.width();
          while (p.x() - reference_u < -0.5 * source.width()) p.x() += source.width();
        }
      }
      grid[j * nx.size() + i] = p;
      // 1: the window's homography, 2: the ground's (kPlaneOnGround); a cell whose nodes
      // differ crosses the line where the plane meets the ground and is computed per pixel.
      const bool ground =
          &HomographyAt(record, r.x + nx[i], r.y + ny[j]) == &record.ground_homography;
      valid[j * nx.size() + i] = ground ? 2 : 1;
    }
  }
  for (std::size_t j = 0; j + 1 < std::max<std::size_t>(ny.size(), 2); ++j) {
    const std::size_t j1 = std::min(j + 1, ny.size() - 1);
    const int y_begin = ny[j], y_end = ny.size() == 1 ? ny[j] : ny[j1];
    for (std::size_t i = 0; i + 1 < std::max<std::size_t>(nx.size(), 2); ++i) {
      const std::size_t i1 = std::min(i + 1, nx.size() - 1);
      const int x_begin = nx[i], x_end = nx.size() == 1 ? nx[i] : nx[i1];
      const std::size_t a = j * nx.size() + i, b = j * nx.size() + i1, c = j1 * nx.size() + i,
                        d = j1 * nx.size() + i1;
      const bool all_valid =
          valid[a] && valid[a] == valid[b] && valid[a] == valid[c] && valid[a] == valid[d];
      for (int y = y_begin; y <= y_end; ++y) {
        const double ty = y_end > y_begin ? double(y - y_begin) / (y_end - y_begin) : 0.0;
        for (int x = x_begin; x <= x_end; ++x) {
          const double tx = x_end > x_begin ? double(x - x_begin) / (x_end - x_begin) : 0.0;
          Eigen::Vector2d p;
          if (all_valid) {
            p = (1 - ty) * ((1 - tx) * grid[a] + tx * grid[b]) +
                ty * ((1 - tx) * grid[c] + tx * grid[d]);
          } else if (!ExactPosition(record, ray_from_virtual_pixel, source, r.x + x, r.y + y, &p)) {
            continue;
          }
          (*positions)[y * r.width + x] = p.cast<float>();
        }
      }
    }
  }
}

int SampleWindow(const cv::Rect& rect, const std::vector<Eigen::Vector2f>& positions,
                 const Camera& source, const cv::Mat& source_image, const cv::Mat& source_labels,
                 int unfilled_gray, cv::Mat* image, cv::Mat* labels) {
  const bool equirect = source.model() == CameraModel::kEquirectangular;
  const int w = source_image.cols, h = source_image.rows;
  const bool with_labels = labels && !labels->empty() && !source_labels.empty();
  const std::uint8_t gray = static_cast<std::uint8_t>(unfilled_gray);
  int unfilled = 0;
  for (int y = 0; y < rect.height; ++y) {
    cv::Vec3b* out = image->ptr<cv::Vec3b>(rect.y + y) + rect.x;
    std::uint8_t* out_label =
        with_labels ? labels->ptr<std::uint8_t>(rect.y + y) + rect.x : nullptr;
    for (int x = 0; x < rect.width; ++x) {
      const Eigen::Vector2f& p = positions[y * rect.width + x];
      float u = p.x(), v = p.y();
      bool inside = !std::isnan(u) && v >= -0.5f && v <= h - 0.5f;
      if (inside && !equirect) inside = u >= -0.5f && u <= w - 0.5f;
      if (!inside) {
        out[x] = cv::Vec3b(gray, gray, gray);
        if (out_label) out_label[x] = static_cast<std::uint8_t>(ObjectClass::kVoid);
        ++unfilled;
        continue;
      }
      if (equirect) {
        u = std::fmod(u, static_cast<float>(w));
        if (u < 0) u += w;
      }
      const float fu = std::floor(u), fv = std::floor(v);
      const float ax = u - fu, ay = v - fv;
      int x0 = static_cast<int>(fu), y0 = static_cast<int>(fv);
      int x1 = x0 + 1, y1 = y0 + 1;
      if (equirect) {
        x0 = (x0 + w) % w;
        x1 = x1 % w;
      } else {
        x0 = std::clamp(x0, 0, w - 1);
        x1 = std::clamp(x1, 0, w - 1);
      }
      y0 = std::clamp(y0, 0, h - 1);
      y1 = std::clamp(y1, 0, h - 1);
      const cv::Vec3b* r0 = source_image.ptr<cv::Vec3b>(y0);
      const cv::Vec3b* r1 = source_image.ptr<cv::Vec3b>(y1);
      const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay,
                  w11 = ax * ay;
      for (int c = 0; c < 3; ++c) {
        const float value = w00 * r0[x0][c] + w10 * r0[x1][c] + w01 * r1[x0][c] + w11 * r1[x1][c];
        out[x][c] = static_cast<std::uint8_t>(std::min(255.0f, value + 0.5f));
      }
      if (out_label) {
        const int nx = ax < 0.5f ? x0 : x1, ny = ay < 0.5f ? y0 : y1;
        out_label[x] = source_labels.ptr<std::uint8_t>(ny)[nx];
      }
    }
  }
  return unfilled;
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
