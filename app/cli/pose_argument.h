#pragma once

#include <string>

#include "engine/geometry/rigid3d.h"

namespace viewseq::cli {

// Parses a `--pose` value "x y z qx qy qz qw" (TUM order, world_from_cam). Throws UsageError
// naming the bad token, a wrong count or a zero quaternion.
Rigid3d ParsePoseArgument(const std::string& text);

}  // namespace viewseq::cli
