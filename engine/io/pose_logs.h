#pragma once

// Pose logs matched to imported frames by timestamp: GPS fixes as planar poses, and the
// interpolation of odometry and trajectories to a frame's time.

#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset.h"
#include "engine/io/trajectory_io.h"

namespace viewseq {

// One GPS/RTK fix: WGS84 latitude and longitude in degrees, heading in degrees clockwise from
// north when the receiver gives one.
struct GpsFix {
  double timestamp = 0;
  double latitude_deg = 0, longitude_deg = 0;
  std::optional<double> heading_deg;
};

// A GPS CSV: header `timestamp,lat,lon` or `timestamp,lat,lon,heading`, then one fix per row.
// Throws InputError naming file, line and field for a missing or different header, a row with
// the wrong number of values, a value that is not a finite number, a latitude outside
// [-90, 90] or a longitude outside [-180, 180], decreasing timestamps, no fix at all.
std::vector<GpsFix> ParseGpsCsv(const std::string& text, const std::string& file_name);

// The fixes as planar poses in the local east-north-up tangent plane around the first fix
// (x east, y north, metres; WGS84 ellipsoid, height 0). The yaw (counter-clockwise from east)
// comes from the heading when given, else from the direction of travel to the next fix that
// is more than 0.05 m away (the last direction is kept when standing).
std::vector<OdometrySample> GpsToLocalPoses(const std::vector<GpsFix>& fixes);

// The planar pose at `timestamp`, linear between the two neighbouring samples (the yaw along
// the shorter arc); nullopt outside [first, last] timestamp. Samples must be sorted.
std::optional<OdometrySample> InterpolateOdometry(const std::vector<OdometrySample>& samples,
                                                  double timestamp);
// The same for a trajectory (positions linear, rotations by slerp).
std::optional<Rigid3d> InterpolateTrajectory(const Trajectory& trajectory, double timestamp);

// Throws InputError naming `file` and field `timestamp` when [log_first, log_last] and
// [frames_first, frames_last] do not overlap ("covers 100-200 s, the frames 0-9.5 s").
void RefuseDisjointTimeRanges(double frames_first, double frames_last, double log_first,
                              double log_last, const std::string& file, const std::string& hint);

}  // namespace viewseq
