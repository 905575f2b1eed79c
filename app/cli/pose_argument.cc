#include "app/cli/pose_argument.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "app/cli/command.h"

namespace viewseq::cli {

Rigid3d ParsePoseArgument(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(value)) {
      throw UsageError("--pose: '" + token + "' is not a finite number");
    }
    values.push_back(value);
  }
  if (values.size() != 7) {
    throw UsageError("--pose expects seven numbers \"x y z qx qy qz qw\", got " +
                     std::to_string(values.size()));
  }
  const Eigen::Quaterniond q(values[6], values[3], values[4], values[5]);
  if (q.norm() < 1e-9) throw UsageError("--pose: the quaternion has zero norm");
  return Rigid3d(q, Eigen::Vector3d(values[0], values[1], values[2]));
}

}  // namespace viewseq::cli
