#include "engine/io/pose_logs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/error.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace {

std::string Seconds(double t) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}

}  // namespace

std::vector<GpsFix> ParseGpsCsv(const std::string& text, const std::string& file_name) {
  const auto lines = SplitLines(text);
  if (lines.empty() || IsBlank(lines[0])) {
    throw InputError(file_name, 1, "header", "missing header line 'timestamp,lat,lon[,heading]'");
  }
  const auto header = SplitAt(lines[0], ',');
  const bool with_heading = header.size() == 4 && header[3] == "heading";
  if (!(header.size() == 3 || with_heading) || header[0] != "timestamp" || header[1] != "lat" ||
      header[2] != "lon") {
    throw InputError(file_name, 1, "header",
                     "expected 'timestamp,lat,lon' or 'timestamp,lat,lon,heading', found '" +
                         std::string(lines[0]) + "'");
  }
  static const char* kFields[] = {"timestamp", "lat", "lon", "heading"};
  const std::size_t columns = with_heading ? 4 : 3;
  std::vector<GpsFix> fixes;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    if (IsBlank(lines[i])) continue;
    const auto fields = SplitAt(lines[i], ',');
    if (fields.size() != columns) {
      throw InputError(file_name, line,
                       fields.size() < columns ? kFields[fields.size()] : kFields[columns - 1],
                       "expected " + std::to_string(columns) + " comma-separated values, found " +
                           std::to_string(fields.size()));
    }
    GpsFix fix;
    fix.timestamp = ParseFiniteDouble(fields[0], file_name, line, "timestamp");
    fix.latitude_deg = ParseFiniteDouble(fields[1], file_name, line, "lat");
    fix.longitude_deg = ParseFiniteDouble(fields[2], file_name, line, "lon");
    if (std::abs(fix.latitude_deg) > 90) {
      throw InputError(file_name, line, "lat",
                       FormatDouble(fix.latitude_deg) + " is outside [-90, 90] degrees");
    }
    if (std::abs(fix.longitude_deg) > 180) {
      throw InputError(file_name, line, "lon",
                       FormatDouble(fix.longitude_deg) + " is outside [-180, 180] degrees");
    }
    if (with_heading) fix.heading_deg = ParseFiniteDouble(fields[3], file_name, line, "heading");
    if (!fixes.empty() && fix.timestamp < fixes.back().timestamp) {
      throw InputError(file_name, line, "timestamp", "timestamps must not decrease");
    }
    fixes.push_back(fix);
  }
  if (fixes.empty()) throw InputError(file_name, 2, "timestamp", "has no fixes");
  return fixes;
}

std::vector<OdometrySample> GpsToLocalPoses(const std::vector<GpsFix>& fixes) {
  // WGS84 geodetic -> ECEF -> east-north-up at the first fix.
  constexpr double a = 6378137.0, f = 1 / 298.257223563;
  const double e2 = f * (2 - f);
  auto ecef = [&](const GpsFix& fix) {
    const double lat = fix.latitude_deg * kPi / 180, lon = fix.longitude_deg * kPi / 180;
    const double n = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
    return Eigen::Vector3d(n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
                           n * (1 - e2) * std::sin(lat));
  };
  std::vector<OdometrySample> poses;
  if (fixes.empty()) return poses;
  const double lat0 = fixes[0].latitude_deg * kPi / 180, lon0 = fixes[0].longitude_deg * kPi / 180;
  const Eigen::Vector3d origin = ecef(fixes[0]);
  Eigen::Matrix3d enu_from_ecef;
  enu_from_ecef << -std::sin(lon0), std::cos(lon0), 0, -std::sin(lat0) * std::cos(lon0),
      -std::sin(lat0) * std::sin(lon0), std::cos(lat0), std::cos(lat0) * std::cos(lon0),
      std::cos(lat0) * std::sin(lon0), std::sin(lat0);
  for (const GpsFix& fix : fixes) {
    const Eigen::Vector3d enu = enu_from_ecef * (ecef(fix) - origin);
    OdometrySample s;
    s.timestamp = fix.timestamp;
    s.x = enu.x();
    s.y = enu.y();
    if (fix.heading_deg) s.yaw = WrapAngle(kPi / 2 - *fix.heading_deg * kPi / 180);
    poses.push_back(s);
  }
  // Without a heading: the direction of travel to the next fix far enough away; where the
  // receiver does not move any more, the previous direction.
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (fixes[i].heading_deg) continue;
    bool found = false;
    for (std::size_t j = i + 1; j < poses.size() && !found; ++j) {
      const double dx = poses[j].x - poses[i].x, dy = poses[j].y - poses[i].y;
      if (std::hypot(dx, dy) > 0.05) {
        poses[i].yaw = std::atan2(dy, dx);
        found = true;
      }
    }
    if (!found) poses[i].yaw = i > 0 ? poses[i - 1].yaw : 0.0;
  }
  return poses;
}

std::optional<OdometrySample> InterpolateOdometry(const std::vector<OdometrySample>& samples,
                                                  double timestamp) {
  if (samples.empty() || timestamp < samples.front().timestamp ||
      timestamp > samples.back().timestamp) {
    return std::nullopt;
  }
  const auto after =
      std::lower_bound(samples.begin(), samples.end(), timestamp,
                       [](const OdometrySample& s, double t) { return s.timestamp < t; });
  if (after == samples.begin() || after->timestamp == timestamp) return *after;
  const OdometrySample& a = *(after - 1);
  const OdometrySample& b = *after;
  const double s = (timestamp - a.timestamp) / (b.timestamp - a.timestamp);
  OdometrySample result;
  result.timestamp = timestamp;
  result.x = a.x + s * (b.x - a.x);
  result.y = a.y + s * (b.y - a.y);
  result.yaw = WrapAngle(a.yaw + s * WrapAngle(b.yaw - a.yaw));
  return result;
}

std::optional<Rigid3d> InterpolateTrajectory(const Trajectory& trajectory, double timestamp) {
  if (trajectory.empty() || timestamp < trajectory.front().timestamp ||
      timestamp > trajectory.back().timestamp) {
    return std::nullopt;
  }
  const auto after =
      std::lower_bound(trajectory.begin(), trajectory.end(), timestamp,
                       [](const StampedPose& p, double t) { return p.timestamp < t; });
  if (after == trajectory.begin() || after->timestamp == timestamp) return after->world_from_cam;
  const StampedPose& a = *(after - 1);
  const StampedPose& b = *after;
  const double s = (timestamp - a.timestamp) / (b.timestamp - a.timestamp);
  return Rigid3d(a.world_from_cam.rotation.slerp(s, b.world_from_cam.rotation),
                 a.world_from_cam.translation +
                     s * (b.world_from_cam.translation - a.world_from_cam.translation));
}

void RefuseDisjointTimeRanges(double frames_first, double frames_last, double log_first,
                              double log_last, const std::string& file, const std::string& hint) {
  if (log_last < frames_first || log_first > frames_last) {
    throw InputError(file, 0, "timestamp",
                     "covers " + Seconds(log_first) + "-" + Seconds(log_last) +
                         " s, which does not overlap the frames' " + Seconds(frames_first) + "-" +
                         Seconds(frames_last) + " s" + hint);
  }
}

}  // namespace viewseq
