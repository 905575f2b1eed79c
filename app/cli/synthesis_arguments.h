#pragma once

#include <memory>

#include "app/cli/command.h"
#include "engine/geometry/camera.h"
#include "engine/io/output_guard.h"
#include "engine/mapping/map.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq::cli {

// What `viewseq synth` and `viewseq generate` share: the keyframe images of a map (with the
// label images of `--dataset` when given). Their synthesis options come from the settings
// tree (settings_arguments.h).
std::shared_ptr<KeyframeImages> KeyframeImagesFromArgs(const Args& args, const Map& map);
// The rule flags every synthesising command shares (--source, --sky-5deg, --ground,
// --ground-distance, --ground-under-planes, --line-of-sight), applied onto `options`, and their
// `own` options followed by their help lines.
void ApplySynthesisRuleArgs(const Args& args, SynthesisOptions* options);
std::vector<OptionSpec> WithSynthesisRuleOptions(std::vector<OptionSpec> own);
// The inputs of a view synthesis, which no output may replace: the --map folder, the
// dataset it was built from, every keyframe image and the --dataset folder.
std::vector<NamedPath> SynthesisInputs(const Args& args, const Map& map);

}  // namespace viewseq::cli
