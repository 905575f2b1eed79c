#include "engine/world/vehicle.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/rng.h"

namespace viewseq {
namespace {

// A piece of the driven path: a straight line or a circular arc.
struct Piece {
  bool arc = false;
  double length = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double heading = 0;  // line heading, or arc start heading
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0;
  double turn = 0;  // signed heading change over the arc (counter-clockwise positive)
};

void PoseOnPiece(const Piece& p, double s, Eigen::Vector2d* position, double* heading) {
  if (!p.arc) {
    *position = p.start + s * Eigen::Vector2d(std::cos(p.heading), std::sin(p.heading));
    *heading = p.heading;
    return;
  }
  const double fraction = p.length > 0 ? s / p.length : 0;
  const double h = p.heading + fraction * p.turn;
  // The centre lies to the left of the heading for left turns, to the right for right turns.
  const double side = p.turn > 0 ? 1.0 : -1.0;
  const Eigen::Vector2d to_vehicle(std::sin(h) * side, -std::cos(h) * side);
  *position = p.center + p.radius * to_vehicle;
  *heading = h;
}

std::vector<Piece> BuildPieces(const std::vector<Eigen::Vector2d>& points, double radius) {
  const std::size_t n = points.size();
  std::vector<Eigen::Vector2d> directions;
  std::vector<double> lengths;
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector2d d = points[i] - points[i - 1];
    lengths.push_back(d.norm());
    directions.push_back(d / d.norm());
  }
  // Tangent length cut from each side of every interior corner.
  std::vector<double> cut(n, 0.0), turn(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = directions[i - 1], b = directions[i];
    turn[i] = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    if (radius <= 0 || std::abs(turn[i]) < 1e-9) continue;
    const double tangent = std::tan(0.5 * std::abs(turn[i]));
    cut[i] = std::min({radius * tangent, 0.5 * lengths[i - 1], 0.5 * lengths[i]});
  }
  std::vector<Piece> pieces;
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector2d d = directions[i - 1];
    Piece line;
    line.start = points[i - 1] + cut[i - 1] * d;
    line.heading = std::atan2(d.y(), d.x());
    line.length = lengths[i - 1] - cut[i - 1] - cut[i];
    if (line.length > 1e-12) pieces.push_back(line);
    if (i + 1 < n && cut[i] > 0) {
      Piece arc;
      arc.arc = true;
      arc.start = points[i] - cut[i] * d;
      arc.heading = line.heading;
      arc.turn = turn[i];
      arc.radius = cut[i] / std::tan(0.5 * std::abs(turn[i]));
      arc.length = arc.radius * std::abs(turn[i]);
      const double side = turn[i] > 0 ? 1.0 : -1.0;
      arc.center = arc.start + side * arc.radius * Eigen::Vector2d(-d.y(), d.x());
      pieces.push_back(arc);
    }
  }
  return pieces;
}

}  // namespace

void DriveOptions::Check() const {
  CheckOption(spacing_m > 0 && std::isfinite(spacing_m), "spacing_m", "must be positive");
  CheckOption(camera_height_m > 0 && std::isfinite(camera_height_m), "camera_height_m",
              "must be positive");
  CheckOption(turn_radius_m >= 0 && std::isfinite(turn_radius_m), "turn_radius_m", "must be >= 0");
  CheckOption(speed_mps > 0 && std::isfinite(speed_mps), "speed_mps", "must be positive");
}

void OdometryNoise::Check() const {
  CheckOption(std::abs(distance_scale_error) < 0.5, "distance_scale_error",
              "must be in (-0.5, 0.5)");
  CheckOption(distance_sigma_per_sqrt_m >= 0 && std::isfinite(distance_sigma_per_sqrt_m),
              "distance_sigma_per_sqrt_m", "must be >= 0");
  CheckOption(yaw_sigma_rad_per_sqrt_m >= 0 && std::isfinite(yaw_sigma_rad_per_sqrt_m),
              "yaw_sigma_rad_per_sqrt_m", "must be >= 0");
  CheckFinite(yaw_bias_rad_per_m, "yaw_bias_rad_per_m");
}

std::vector<VehiclePose> DriveRoute(const std::vector<Eigen::Vector2d>& route,
                                    const DriveOptions& options) {
  options.Check();
  std::vector<Eigen::Vector2d> points;
  for (const auto& p : route) {
    if (!p.allFinite()) throw InputError("route: point is not finite");
    if (points.empty() || (p - points.back()).norm() > 1e-9) points.push_back(p);
  }
  if (points.size() < 2) throw InputError("route: needs at least two distinct points");
  const std::vector<Piece> pieces = BuildPieces(points, options.turn_radius_m);
  double total = 0;
  for (const Piece& p : pieces) total += p.length;
  std::vector<VehiclePose> poses;
  std::size_t piece = 0;
  double piece_start = 0;
  for (std::size_t k = 0;; ++k) {
    const double s = static_cast<double>(k) * options.spacing_m;
    if (s > total + 1e-9) break;
    while (piece + 1 < pieces.size() && s >= piece_start + pieces[piece].length) {
      piece_start += pieces[piece].length;
      ++piece;
    }
    VehiclePose pose;
    pose.distance_m = s;
    pose.timestamp = s / options.speed_mps;
    PoseOnPiece(pieces[piece], std::min(s - piece_start, pieces[piece].length), &pose.position,
                &pose.heading_rad);
    pose.heading_rad = WrapAngle(pose.heading_rad);
    pose.world_from_cam = WorldFromCamFromHeading(
        Eigen::Vector3d(pose.position.x(), pose.position.y(), options.camera_height_m),
        pose.heading_rad);
    poses.push_back(pose);
  }
  return poses;
}

std::vector<OdometrySample> SimulateOdometry(const std::vector<VehiclePose>& truth,
                                             const OdometryNoise& noise) {
  noise.Check();
  std::vector<OdometrySample> samples;
  if (truth.empty()) return samples;
  Rng rng = MakeRng(noise.seed, 0x0d0);
  std::normal_distribution<double> normal(0.0, 1.0);
  OdometrySample current;
  current.timestamp = truth.front().timestamp;
  if (noise.start_at_true_pose) {
    current.x = truth.front().position.x();
    current.y = truth.front().position.y();
    current.yaw = truth.front().heading_rad;
  }
  samples.push_back(current);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double ds = std::max(0.0, truth[i].distance_m - truth[i - 1].distance_m);
    const double dyaw = WrapAngle(truth[i].heading_rad - truth[i - 1].heading_rad);
    const double root = std::sqrt(ds);
    const double ds_measured = ds * (1.0 + noise.distance_scale_error) +
                               noise.distance_sigma_per_sqrt_m * root * normal(rng);
    const double dyaw_measured =
        dyaw + noise.yaw_bias_rad_per_m * ds + noise.yaw_sigma_rad_per_sqrt_m * root * normal(rng);
    // Midpoint integration of the planar motion.
    const double mid = current.yaw + 0.5 * dyaw_measured;
    current.x += ds_measured * std::cos(mid);
    current.y += ds_measured * std::sin(mid);
    current.yaw = WrapAngle(current.yaw + dyaw_measured);
    current.timestamp = truth[i].timestamp;
    samples.push_back(current);
  }
  return samples;
}

}  // namespace viewseq
