#include "engine/mapping/triangulation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "engine/geometry/triangulation.h"

namespace viewseq {

std::optional<Eigen::Vector3d> TriangulateMultipleRays(const std::vector<Eigen::Vector3d>& centers,
                                                       const std::vector<Eigen::Vector3d>& rays) {
  if (centers.size() != rays.size() || centers.size() < 2) return std::nullopt;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const Eigen::Vector3d d = rays[i].normalized();
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += p;
    rhs += p * centers[i];
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (s(0) <= 0 || s(2) / s(0) < 1e-8) return std::nullopt;
  const Eigen::Vector3d point = svd.solve(rhs);
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if ((point - centers[i]).dot(rays[i]) <= 0) return std::nullopt;
  }
  if (!point.allFinite()) return std::nullopt;
  return point;
}

std::optional<Eigen::Vector3d> TriangulateTrack(
    const std::vector<TrackObservation>& observations, const std::vector<Rigid3d>& world_from_cam,
    const std::vector<Eigen::Matrix3d>& world_from_cam_rotation,
    const TrackTriangulationOptions& options) {
  if (static_cast<int>(observations.size()) < options.min_track_length) return std::nullopt;
  const TrackObservation& first = observations.front();
  const TrackObservation& last = observations.back();
  TriangulationOptions two_rays;
  two_rays.min_parallax_deg = std::max(0.01, options.min_parallax_deg);
  const Ray a{world_from_cam[first.frame].translation,
              world_from_cam_rotation[first.frame] * first.bearing};
  const Ray b{world_from_cam[last.frame].translation,
              world_from_cam_rotation[last.frame] * last.bearing};
  const std::optional<TriangulatedPoint> p = TriangulateMidpoint(a, b, two_rays);
  if (!p || p->parallax_deg < options.min_parallax_deg) return std::nullopt;
  Eigen::Vector3d position = p->point;
  if (options.refine_with_all_observations) {
    // The paper's two-view point, refined on every ray of the track: tracking noise averages
    // out (the first/last pair still decides which tracks qualify). Rays weighted by distance
    // would be the angular optimum; the nearest-point solution is close for the short tracks
    // here, and the angular check below guards it.
    std::vector<Eigen::Vector3d> centers, rays;
    for (const TrackObservation& o : observations) {
      centers.push_back(world_from_cam[o.frame].translation);
      rays.push_back(world_from_cam_rotation[o.frame] * o.bearing);
    }
    if (const auto refined = TriangulateMultipleRays(centers, rays)) position = *refined;
  }
  if (std::min(p->depth1, p->depth2) > options.max_point_distance_m) return std::nullopt;
  const double cos_limit = std::cos(DegToRad(options.max_reprojection_deg));
  for (const TrackObservation& o : observations) {
    const Eigen::Vector3d in_cam = world_from_cam_rotation[o.frame].transpose() *
                                   (position - world_from_cam[o.frame].translation);
    const double n = in_cam.norm();
    if (n <= 0 || in_cam.dot(o.bearing) / n < cos_limit) return std::nullopt;
  }
  if (!position.allFinite()) return std::nullopt;
  return position;
}

}  // namespace viewseq
