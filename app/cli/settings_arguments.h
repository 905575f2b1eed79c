// The pipeline settings tree of a command: `--settings FILE` (every command accepts it), the
// quick preset (--quick) and the flags that set fields of the tree.
#pragma once

#include <vector>

#include "app/cli/command.h"
#include "engine/geometry/camera.h"
#include "engine/pipeline/pipeline_settings.h"

namespace viewseq::cli {

// The help line of `--settings`, which RegisterCommand adds to every command.
OptionSpec SettingsOptionSpec();

// The tree a command runs with: the defaults (the quick preset with --quick), the --settings
// file over them, then the command's flags (ApplySettingsArgs), checked. Throws IoError /
// InputError naming the file and field of a bad settings file, OptionsError for a flag value
// out of range.
PipelineSettings SettingsFromArgs(const Args& args);

// Applies the flags that set fields of the tree, each only when given (a flag a command does
// not declare is never given): views (--window, --window-px, --hfov), --method ours|paper,
// synthesis (--min-points, --near, --far, --sky-angle and the rule flags of
// synthesis_arguments.h), scaling (--nominal-depth), placement (--spacing, --turn-threshold,
// --training-views, --training-spacing), mapping (--min-track, --features-per-bucket,
// --max-features, --min-parallax, the flow-point flags), learning (command_demo_args.h) and
// the experiment (--seed, --encoding, --inputs-per-location, --sensitivity).
void ApplySettingsArgs(const Args& args, PipelineSettings* settings);

// The camera of generated views: --camera when given, else the tree's views.
Camera ViewCameraFromArgs(const Args& args, const PipelineSettings& settings);

// Every flag ApplySettingsArgs reads, after `own` (`viewseq settings show` declares them all).
std::vector<OptionSpec> WithAllSettingsOptions(std::vector<OptionSpec> own);

}  // namespace viewseq::cli
