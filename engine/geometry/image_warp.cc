#include "engine/geometry/image_warp.h"

#include <cmath>
#include <cstring>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

// Map value for destination pixels the source cannot see: far outside any padded image, so
// cv::remap fills them with the border value.
constexpr float kUnseen = -1000.0f;

// Pads an equirectangular image by one pixel on every side with its true neighbours: columns
// wrap around the seam; the row above the top (below the bottom) is the row across the pole,
// i.e. the first (last) row shifted by half the width.
cv::Mat PadEquirect(const cv::Mat& src) {
  const int width = src.cols, height = src.rows;
  cv::Mat padded(height + 2, width + 2, src.type());
  src.copyTo(padded(cv::Rect(1, 1, width, height)));
  src.col(width - 1).copyTo(padded(cv::Rect(0, 1, 1, height)));
  src.col(0).copyTo(padded(cv::Rect(width + 1, 1, 1, height)));
  const std::size_t pixel_bytes = src.elemSize();
  const int half = width / 2;
  for (const auto& [padded_row, source_row] : {std::pair{0, 1}, std::pair{height + 1, height}}) {
    const unsigned char* across_pole = padded.ptr(source_row);
    unsigned char* out = padded.ptr(padded_row);
    for (int x = 0; x < width + 2; ++x) {
      // Padded column x holds source column x - 1 (mod width); across the pole add half a turn.
      const int column = ((x - 1 + half) % width + width) % width + 1;
      std::memcpy(out + x * pixel_bytes, across_pole + column * pixel_bytes, pixel_bytes);
    }
  }
  return padded;
}

}  // namespace

RemapMaps ComputeRemapMaps(const Camera& src_camera, const Camera& dst_camera,
                           const Eigen::Matrix3d& src_from_dst) {
  RemapMaps maps;
  const int width = dst_camera.width(), height = dst_camera.height();
  if (width < 1 || height < 1) throw InputError("remap: destination camera has no pixels");
  maps.map_x.create(height, width, CV_32FC1);
  maps.map_y.create(height, width, CV_32FC1);
  maps.wraps_horizontally = src_camera.model() == CameraModel::kEquirectangular;
  const float offset = maps.wraps_horizontally ? 1.0f : 0.0f;
  const bool fast_pinhole =
      dst_camera.model() == CameraModel::kPinhole && !dst_camera.HasDistortion();
  ParallelFor(static_cast<std::size_t>(height), [&](std::size_t row) {
    const int y = static_cast<int>(row);
    float* map_x = maps.map_x.ptr<float>(y);
    float* map_y = maps.map_y.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      Eigen::Vector3d bearing_in_dst;
      if (fast_pinhole) {
        bearing_in_dst = Eigen::Vector3d((x - dst_camera.cx()) / dst_camera.fx(),
                                         (y - dst_camera.cy()) / dst_camera.fy(), 1.0);
      } else {
        bearing_in_dst = dst_camera.Unproject(Eigen::Vector2d(x, y));
      }
      const auto pixel = src_camera.Project(src_from_dst * bearing_in_dst);
      if (!pixel) {
        map_x[x] = kUnseen;
        map_y[x] = kUnseen;
        continue;
      }
      map_x[x] = static_cast<float>(pixel->x()) + offset;
      map_y[x] = static_cast<float>(pixel->y()) + offset;
    }
  });
  return maps;
}

cv::Mat ApplyRemapMaps(const cv::Mat& src, const RemapMaps& maps, const cv::Scalar& border,
                       int interpolation) {
  if (src.empty()) throw InputError("remap: empty source image");
  cv::Mat result;
  const cv::Mat source = maps.wraps_horizontally ? PadEquirect(src) : src;
  cv::remap(source, result, maps.map_x, maps.map_y, interpolation, cv::BORDER_CONSTANT, border);
  return result;
}

cv::Mat RemapThroughCameras(const cv::Mat& src, const Camera& src_camera, const Camera& dst_camera,
                            const Eigen::Matrix3d& src_from_dst, const cv::Scalar& border,
                            int interpolation) {
  if (src.cols != src_camera.width() || src.rows != src_camera.height()) {
    throw InputError("remap: source image is " + std::to_string(src.cols) + "x" +
                     std::to_string(src.rows) + " but its camera is " +
                     std::to_string(src_camera.width()) + "x" +
                     std::to_string(src_camera.height()));
  }
  return ApplyRemapMaps(src, ComputeRemapMaps(src_camera, dst_camera, src_from_dst), border,
                        interpolation);
}

cv::Mat ExtractPerspective(const cv::Mat& equirect_image, const Camera& equirect_camera,
                           const Camera& pinhole, const Eigen::Matrix3d& equirect_from_virtual) {
  if (equirect_camera.model() != CameraModel::kEquirectangular) {
    throw InputError("ExtractPerspective: the source camera must be equirectangular");
  }
  return RemapThroughCameras(equirect_image, equirect_camera, pinhole, equirect_from_virtual);
}

Eigen::Matrix3d VirtualViewRotation(double yaw_rad, double pitch_rad) {
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()).matrix();
  // Positive pitch looks up, i.e. towards -y: a rotation about +x by +pitch takes the forward
  // axis z to (0, -sin(pitch), cos(pitch)).
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX()).matrix();
  return yaw * pitch;
}

}  // namespace viewseq
