#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace viewseq {

enum class CameraModel { kPinhole, kEquirectangular };

// A camera model with its intrinsics. Value type, cheap to copy, safe to share between
// threads. Pixel centres are at integer coordinates: pixel (0, 0) covers [-0.5, 0.5]^2.
// Camera frame: x right, y down, z forward.
//
// Pinhole: u = fx * x' + cx, v = fy * y' + cy, with (x', y') the normalised coordinates
// after optional radial-tangential distortion (k1, k2, p1, p2; OpenCV's model).
// Equirectangular: longitude = atan2(x, z) in [-pi, pi) maps to u from left to right,
// latitude = asin(y / |p|) in [-pi/2, pi/2] (positive downwards) maps to v from top to bottom:
// u = (lon / (2 pi) + 0.5) * width - 0.5, v = (lat / pi + 0.5) * height - 0.5.
class Camera {
 public:
  Camera() = default;

  static Camera Pinhole(int width, int height, double fx, double fy, double cx, double cy);
  // Square pixels, principal point at the image centre, horizontal field of view in degrees.
  static Camera PinholeFromHfov(int width, int height, double hfov_deg);
  static Camera Equirectangular(int width, int height);

  // Parses `pinhole:WxH:hfov=DEG`, `pinhole:WxH:fx=F,fy=F,cx=C,cy=C[,k1=..,k2=..,p1=..,p2=..]`
  // or `equirect:WxH`. Throws InputError naming the part that is wrong.
  static Camera Parse(std::string_view text);
  // The inverse of Parse (always the explicit fx/fy/cx/cy form for pinhole).
  std::string ToString() const;

  CameraModel model() const { return model_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  double k1() const { return k1_; }
  double k2() const { return k2_; }
  double p1() const { return p1_; }
  double p2() const { return p2_; }
  bool HasDistortion() const { return k1_ != 0 || k2_ != 0 || p1_ != 0 || p2_ != 0; }
  Camera WithDistortion(double k1, double k2, double p1, double p2) const;
  // The 3x3 intrinsic matrix (pinhole only; identity for equirectangular).
  Eigen::Matrix3d K() const;
  // Horizontal field of view in degrees (360 for equirectangular).
  double HorizontalFovDeg() const;

  // Projects a point in camera coordinates to a pixel. Returns nullopt for points behind a
  // pinhole camera (z <= 1e-9) and for the origin. Pixels may lie outside the image.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_in_cam) const;
  // The unit bearing vector in camera coordinates of a pixel (pinhole: z > 0).
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const;
  // True when the pixel lies inside the image area [-0.5, size - 0.5).
  bool IsInside(const Eigen::Vector2d& pixel) const;

  // Distortion helpers for pinhole: normalised undistorted <-> distorted coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalised) const;
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted) const;

  bool operator==(const Camera& other) const = default;

 private:
  CameraModel model_ = CameraModel::kPinhole;
  int width_ = 0;
  int height_ = 0;
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
  double k1_ = 0, k2_ = 0, p1_ = 0, p2_ = 0;
};

// The largest image this program makes (rendered or synthesised): 8192 x 4096, 32 Mpx. A
// colour image, its labels and its depth then take about 270 MB; a larger camera would ask
// for gigabytes per image.
inline constexpr std::int64_t kMaxImagePixels = 8192LL * 4096LL;

// Throws InputError naming the camera when it has more than kMaxImagePixels pixels; call it
// before an image of the camera's size is allocated.
void CheckImagePixels(const Camera& camera);

}  // namespace viewseq
