#include "engine/synthesis/plane_sweep.h"

#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/core.hpp>

namespace viewseq::synthesis_detail {

SweepSources ChooseSweepSources(const std::vector<Keyframe>& keyframes, int reference,
                                double baseline_m) {
  SweepSources sources;
  sources.reference = reference;
  if (reference < 0 || reference >= static_cast<int>(keyframes.size())) return sources;
  const Eigen::Vector3d centre = keyframes[reference].world_from_cam.translation;
  auto far_enough = [&](int k) {
    return (keyframes[k].world_from_cam.translation - centre).norm() >= baseline_m;
  };
  for (int k = reference - 1; k >= 0; --k) {
    if (far_enough(k)) {
      sources.partners[0] = k;
      break;
    }
  }
  for (int k = reference + 1; k < static_cast<int>(keyframes.size()); ++k) {
    if (far_enough(k)) {
      sources.partners[1] = k;
      break;
    }
  }
  return sources;
}

std::vector<double> SweepDepths(double near_m, double far_m, int count) {
  std::vector<double> depths;
  const double ratio = count > 1 ? std::pow(far_m / near_m, 1.0 / (count - 1)) : 1.0;
  double d = near_m;
  for (int i = 0; i < count; ++i, d *= ratio) depths.push_back(d);
  return depths;
}

namespace {

// Grey level (mean of the channels) at a pixel position, bilinear; columns wrap for
// panoramas. nullopt outside the image.
std::optional<double> GreyAt(const cv::Mat& image, const Eigen::Vector2d& p, bool wrap) {
  const double x = p.x(), y = p.y();
  if (y < 0 || y > image.rows - 1) return std::nullopt;
  if (!wrap && (x < 0 || x > image.cols - 1)) return std::nullopt;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto grey = [&](int u, int v) {
    if (wrap) u = ((u % image.cols) + image.cols) % image.cols;
    u = std::min(u, image.cols - 1);
    v = std::min(v, image.rows - 1);
    const cv::Vec3b& c = image.at<cv::Vec3b>(v, u);
    return (c[0] + c[1] + c[2]) / 3.0;
  };
  return (1 - fy) * ((1 - fx) * grey(x0, y0) + fx * grey(x0 + 1, y0)) +
         fy * ((1 - fx) * grey(x0, y0 + 1) + fx * grey(x0 + 1, y0 + 1));
}

// Zero-normalised cross-correlation of two equally long sample vectors; -1 when either is
// flat.
double Zncc(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = a.size();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa <= 1e-9 || sbb <= 1e-9) return -1;
  return sab / std::sqrt(saa * sbb);
}

// One source's samples of the window's rays ended at `depth` (infinite: directions only);
// false when a ray leaves its image or falls behind it.
bool SampleSource(const cv::Mat& image, const Keyframe& keyframe, const Rigid3d& cam_from_world,
                  const Rigid3d& world_from_view, const std::vector<Eigen::Vector3d>& rays,
                  double depth, std::vector<double>* values) {
  const bool wrap = keyframe.camera.model() == CameraModel::kEquirectangular;
  values->clear();
  for (const Eigen::Vector3d& ray : rays) {
    const Eigen::Vector3d in_cam =
        std::isfinite(depth)
            ? Eigen::Vector3d(cam_from_world * (world_from_view * (ray * depth)))
            : Eigen::Vector3d(cam_from_world.rotation * (world_from_view.rotation * ray));
    const std::optional<Eigen::Vector2d> pixel = keyframe.camera.Project(in_cam);
    if (!pixel) return false;
    const std::optional<double> grey = GreyAt(image, *pixel, wrap);
    if (!grey) return false;
    values->push_back(*grey);
  }
  return true;
}

// Mean correlation of the reference's samples with each partner's at `depth`; NaN when the
// reference or every partner cannot sample it.
double ScoreAt(const std::vector<cv::Mat>& images, const std::vector<const Keyframe*>& sources,
               const std::vector<Rigid3d>& cam_from_world, const Rigid3d& world_from_view,
               const std::vector<Eigen::Vector3d>& rays, double depth,
               std::vector<double>* reference_values) {
  if (!SampleSource(images[0], *sources[0], cam_from_world[0], world_from_view, rays, depth,
                    reference_values)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<double> values;
  double sum = 0;
  int n = 0;
  for (std::size_t s = 1; s < sources.size(); ++s) {
    if (!SampleSource(images[s], *sources[s], cam_from_world[s], world_from_view, rays, depth,
                      &values)) {
      continue;
    }
    sum += Zncc(*reference_values, values);
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double StandardDeviation(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  m /= v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / v.size());
}

}  // namespace

SweepResult SweepWindowDepth(const KeyframeImages& images, const std::vector<Keyframe>& keyframes,
                             const SweepSources& sources, const Rigid3d& world_from_cam,
                             const std::vector<Eigen::Vector3d>& rays,
                             const std::vector<double>& depths_m, double min_texture_grey,
                             double min_score, double min_margin) {
  SweepResult result;
  if (sources.reference < 0 || rays.empty() || depths_m.empty()) return result;
  std::vector<const Keyframe*> used = {&keyframes[sources.reference]};
  std::vector<cv::Mat> used_images = {images.Image(sources.reference)};
  for (int k : sources.partners) {
    if (k < 0) continue;
    used.push_back(&keyframes[k]);
    used_images.push_back(images.Image(k));
  }
  if (used.size() < 2) return result;
  std::vector<Rigid3d> cam_from_world;
  for (const Keyframe* k : used) cam_from_world.push_back(k->world_from_cam.Inverse());
  std::vector<double> reference_values;
  result.infinity_score = ScoreAt(used_images, used, cam_from_world, world_from_cam, rays,
                                  std::numeric_limits<double>::infinity(), &reference_values);
  if (!std::isfinite(result.infinity_score) ||
      StandardDeviation(reference_values) < min_texture_grey) {
    return result;
  }
  double best = -2;
  std::size_t best_index = depths_m.size();
  for (std::size_t i = 0; i < depths_m.size(); ++i) {
    const double score = ScoreAt(used_images, used, cam_from_world, world_from_cam, rays,
                                 depths_m[i], &reference_values);
    if (std::isfinite(score) && score > best) {
      best = score;
      best_index = i;
    }
  }
  if (best_index + 1 >= depths_m.size() || best < min_score ||
      best < result.infinity_score + min_margin) {
    return result;
  }
  result.depth = depths_m[best_index];
  result.score = best;
  return result;
}

}  // namespace viewseq::synthesis_detail
