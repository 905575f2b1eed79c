#include "app/cli/flow_point_arguments.h"

namespace viewseq::cli {

void ApplyFlowPointArgs(const Args& args, MappingOptions* options) {
  if (args.Has("no-flow-points")) options->flow_points = false;
  FlowPointOptions& f = options->flow;
  f.grid_step_deg = args.GetDouble("flow-step", f.grid_step_deg);
  f.baseline_m = args.GetDouble("flow-baseline", f.baseline_m);
  f.long_baseline_m = args.GetDouble("flow-long-baseline", f.long_baseline_m);
  f.pair_every = static_cast<int>(args.GetInt("flow-pair-every", f.pair_every));
  f.max_round_trip_px = args.GetDouble("flow-round-trip", f.max_round_trip_px);
}

std::vector<OptionSpec> WithFlowPointOptions(std::vector<OptionSpec> own) {
  const std::vector<OptionSpec> flow = {
      {"no-flow-points", "", "map: no points from dense optical flow between keyframe pairs", ""},
      {"flow-step", "DEG", "map: flow points on a grid of this angular step", "5.625"},
      {"flow-baseline", "M", "map: baseline of a flow pair", "1"},
      {"flow-long-baseline", "M", "map: also a flow pair of this baseline (0: none)", "0"},
      {"flow-pair-every", "N", "map: every N-th keyframe starts a flow pair", "4"},
      {"flow-round-trip", "PX", "map: flow there and back must return within this", "1"},
  };
  own.insert(own.end(), flow.begin(), flow.end());
  return own;
}

}  // namespace viewseq::cli
