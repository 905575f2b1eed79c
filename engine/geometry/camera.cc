#include "engine/geometry/camera.h"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "engine/core/error.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {
namespace {

std::vector<std::string_view> Split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

double ParseNumber(std::string_view text, std::string_view context) {
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || !std::isfinite(value)) {
    throw InputError("camera '" + std::string(context) + "': '" + copy +
                     "' is not a finite number");
  }
  return value;
}

void ParseSize(std::string_view text, std::string_view context, int* width, int* height) {
  const auto parts = Split(text, 'x');
  if (parts.size() != 2) {
    throw InputError("camera '" + std::string(context) + "': size '" + std::string(text) +
                     "' must be WIDTHxHEIGHT");
  }
  const double w = ParseNumber(parts[0], context), h = ParseNumber(parts[1], context);
  if (w < 1 || h < 1 || w > 65536 || h > 65536 || w != std::floor(w) || h != std::floor(h)) {
    throw InputError("camera '" + std::string(context) + "': size '" + std::string(text) +
                     "' must be two positive integers");
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
}

}  // namespace

Camera Camera::Pinhole(int width, int height, double fx, double fy, double cx, double cy) {
  Camera camera;
  camera.model_ = CameraModel::kPinhole;
  camera.width_ = width;
  camera.height_ = height;
  camera.fx_ = fx;
  camera.fy_ = fy;
  camera.cx_ = cx;
  camera.cy_ = cy;
  return camera;
}

Camera Camera::PinholeFromHfov(int width, int height, double hfov_deg) {
  const double f = 0.5 * width / std::tan(0.5 * DegToRad(hfov_deg));
  return Pinhole(width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1));
}

Camera Camera::Equirectangular(int width, int height) {
  Camera camera;
  camera.model_ = CameraModel::kEquirectangular;
  camera.width_ = width;
  camera.height_ = height;
  return camera;
}

Camera Camera::WithDistortion(double k1, double k2, double p1, double p2) const {
  Camera camera = *this;
  camera.k1_ = k1;
  camera.k2_ = k2;
  camera.p1_ = p1;
  camera.p2_ = p2;
  return camera;
}

Camera Camera::Parse(std::string_view text) {
  const auto parts = Split(text, ':');
  if (parts.empty() || (parts[0] != "pinhole" && parts[0] != "equirect")) {
    throw InputError("camera '" + std::string(text) +
                     "': model must be 'pinhole' or 'equirect' (e.g. pinhole:640x480:hfov=70)");
  }
  int width = 0, height = 0;
  if (parts[0] == "equirect") {
    if (parts.size() != 2) {
      throw InputError("camera '" + std::string(text) + "': expected equirect:WIDTHxHEIGHT");
    }
    ParseSize(parts[1], text, &width, &height);
    return Equirectangular(width, height);
  }
  if (parts.size() != 3) {
    throw InputError("camera '" + std::string(text) +
                     "': expected pinhole:WxH:hfov=DEG or pinhole:WxH:fx=..,fy=..,cx=..,cy=..");
  }
  ParseSize(parts[1], text, &width, &height);
  std::map<std::string, double> values;
  for (std::string_view item : Split(parts[2], ',')) {
    const auto key_value = Split(item, '=');
    if (key_value.size() != 2) {
      throw InputError("camera '" + std::string(text) + "': '" + std::string(item) +
                       "' must be key=value");
    }
    const std::string key(key_value[0]);
    static const char* kKeys[] = {"hfov", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"};
    bool known = false;
    for (const char* k : kKeys) known |= key == k;
    if (!known) throw InputError("camera '" + std::string(text) + "': unknown key '" + key + "'");
    values[key] = ParseNumber(key_value[1], text);
  }
  Camera camera;
  if (values.count("hfov")) {
    const double hfov = values["hfov"];
    if (hfov <= 0 || hfov >= 180) {
      throw InputError("camera '" + std::string(text) + "': hfov must be in (0, 180) degrees");
    }
    camera = PinholeFromHfov(width, height, hfov);
  } else {
    for (const char* k : {"fx", "fy", "cx", "cy"}) {
      if (!values.count(k)) {
        throw InputError("camera '" + std::string(text) + "': missing '" + k + "' (or give hfov)");
      }
    }
    if (values["fx"] <= 0 || values["fy"] <= 0) {
      throw InputError("camera '" + std::string(text) + "': fx and fy must be positive");
    }
    camera = Pinhole(width, height, values["fx"], values["fy"], values["cx"], values["cy"]);
  }
  return camera.WithDistortion(values["k1"], values["k2"], values["p1"], values["p2"]);
}

std::string Camera::ToString() const {
  std::ostringstream out;
  out.precision(12);
  if (model_ == CameraModel::kEquirectangular) {
    out << "equirect:" << width_ << "x" << height_;
    return out.str();
  }
  out << "pinhole:" << width_ << "x" << height_ << ":fx=" << fx_ << ",fy=" << fy_ << ",cx=" << cx_
      << ",cy=" << cy_;
  if (HasDistortion()) out << ",k1=" << k1_ << ",k2=" << k2_ << ",p1=" << p1_ << ",p2=" << p2_;
  return out.str();
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  if (model_ == CameraModel::kPinhole) {
    k(0, 0) = fx_;
    k(1, 1) = fy_;
    k(0, 2) = cx_;
    k(1, 2) = cy_;
  }
  return k;
}

double Camera::HorizontalFovDeg() const {
  if (model_ == CameraModel::kEquirectangular) return 360.0;
  return RadToDeg(std::atan((cx_ + 0.5) / fx_) + std::atan((width_ - 0.5 - cx_) / fx_));
}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& n) const {
  if (!HasDistortion()) return n;
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1_ * r2 + k2_ * r2 * r2;
  return {x * radial + 2 * p1_ * x * y + p2_ * (r2 + 2 * x * x),
          y * radial + p1_ * (r2 + 2 * y * y) + 2 * p2_ * x * y};
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& distorted) const {
  if (!HasDistortion()) return distorted;
  // Newton iterations on Distort(n) = distorted with a numeric Jacobian; converges in a few
  // steps for the moderate distortion of real lenses.
  Eigen::Vector2d n = distorted;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d residual = Distort(n) - distorted;
    if (residual.squaredNorm() < 1e-24) break;
    constexpr double kStep = 1e-7;
    Eigen::Matrix2d jacobian;
    jacobian.col(0) = (Distort(n + Eigen::Vector2d(kStep, 0)) - Distort(n)) / kStep;
    jacobian.col(1) = (Distort(n + Eigen::Vector2d(0, kStep)) - Distort(n)) / kStep;
    n -= jacobian.inverse() * residual;
  }
  return n;
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& p) const {
  if (model_ == CameraModel::kEquirectangular) {
    const double norm = p.norm();
    if (norm < 1e-12) return std::nullopt;
    const double longitude = std::atan2(p.x(), p.z());
    const double latitude = std::asin(std::clamp(p.y() / norm, -1.0, 1.0));
    double u = (longitude / (2 * kPi) + 0.5) * width_ - 0.5;
    // Straight behind (longitude +pi) belongs to the left border, so that every direction
    // lands inside [-0.5, width - 0.5).
    if (u >= width_ - 0.5) u -= width_;
    return Eigen::Vector2d(u, (latitude / kPi + 0.5) * height_ - 0.5);
  }
  if (p.z() <= 1e-9) return std::nullopt;
  const Eigen::Vector2d n = Distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return Eigen::Vector2d(fx_ * n.x() + cx_, fy_ * n.y() + cy_);
}

Eigen::Vector3d Camera::Unproject(const Eigen::Vector2d& pixel) const {
  if (model_ == CameraModel::kEquirectangular) {
    const double longitude = ((pixel.x() + 0.5) / width_ - 0.5) * 2 * kPi;
    const double latitude = ((pixel.y() + 0.5) / height_ - 0.5) * kPi;
    return Eigen::Vector3d(std::cos(latitude) * std::sin(longitude), std::sin(latitude),
                           std::cos(latitude) * std::cos(longitude));
  }
  const Eigen::Vector2d n =
      Undistort(Eigen::Vector2d((pixel.x() - cx_) / fx_, (pixel.y() - cy_) / fy_));
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

bool Camera::IsInside(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_ - 0.5 &&
         pixel.y() < height_ - 0.5;
}

void CheckImagePixels(const Camera& camera) {
  const std::int64_t pixels = std::int64_t{camera.width()} * camera.height();
  if (pixels > kMaxImagePixels) {
    throw InputError("camera " + camera.ToString() + ": " + std::to_string(camera.width()) + "x" +
                     std::to_string(camera.height()) + " is " + std::to_string(pixels) +
                     " pixels, more than the " + std::to_string(kMaxImagePixels) +
                     " (8192x4096) an image may have");
  }
}

}  // namespace viewseq
