#include "engine/io/trajectory_io.h"

#include <string_view>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/text_fields.h"

namespace viewseq {

Trajectory ParseTumTrajectory(const std::string& text, const std::string& file_name) {
  static const char* kFields[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  Trajectory trajectory;
  const auto lines = SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_number = static_cast<int>(i) + 1;
    const std::string_view line = lines[i];
    if (IsBlank(line)) continue;
    const auto fields = SplitWhitespace(line);
    if (fields.front().front() == '#') continue;
    if (fields.size() != 8) {
      throw InputError(file_name, line_number, fields.size() < 8 ? kFields[fields.size()] : "qw",
                       "expected 8 values 'timestamp tx ty tz qx qy qz qw', found " +
                           std::to_string(fields.size()));
    }
    double values[8];
    for (int k = 0; k < 8; ++k) {
      values[k] = ParseFiniteDouble(fields[k], file_name, line_number, kFields[k]);
    }
    const Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    if (q.norm() < 1e-9) throw InputError(file_name, line_number, "qw", "quaternion has zero norm");
    if (!trajectory.empty() && values[0] < trajectory.back().timestamp) {
      throw InputError(file_name, line_number, "timestamp",
                       "timestamps must not decrease (" + FormatDouble(values[0]) + " after " +
                           FormatDouble(trajectory.back().timestamp) + ")");
    }
    StampedPose pose;
    pose.timestamp = values[0];
    pose.world_from_cam = Rigid3d(q, Eigen::Vector3d(values[1], values[2], values[3]));
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory ReadTumTrajectory(const std::filesystem::path& path) {
  return ParseTumTrajectory(ReadFileToString(path), path.string());
}

std::string FormatTumTrajectory(const Trajectory& trajectory) {
  std::string text = "# timestamp tx ty tz qx qy qz qw (world_from_cam)\n";
  char buffer[320];
  for (const StampedPose& pose : trajectory) {
    const Eigen::Vector3d& t = pose.world_from_cam.translation;
    const Eigen::Quaterniond& q = pose.world_from_cam.rotation;
    std::snprintf(buffer, sizeof buffer, "%.6f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  pose.timestamp, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    text += buffer;
  }
  return text;
}

void WriteTumTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, FormatTumTrajectory(trajectory));
}

double TrajectoryLength(const Trajectory& trajectory) {
  double length = 0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    length +=
        (trajectory[i].world_from_cam.translation - trajectory[i - 1].world_from_cam.translation)
            .norm();
  }
  return length;
}

}  // namespace viewseq
