#pragma once

#include <vector>

#include "app/cli/command.h"
#include "engine/mapping/visual_odometry.h"

namespace viewseq::cli {

// The flow-point flags of `map`, `demo` and `study` (--no-flow-points, --flow-step,
// --flow-baseline, --flow-pair-every, --flow-round-trip) onto `options`, and `own` options
// followed by their help lines.
void ApplyFlowPointArgs(const Args& args, MappingOptions* options);
std::vector<OptionSpec> WithFlowPointOptions(std::vector<OptionSpec> own);

}  // namespace viewseq::cli
