// Learning and filter settings shared by `viewseq demo` and `viewseq evaluate`.
#pragma once

#include <vector>

#include "app/cli/command.h"
#include "engine/pipeline/pipeline_settings.h"

namespace viewseq::cli {

// Applies --jitter-copies, --stratified-folds, --recognizer-poses (demo only), --likelihood,
// --p-stay, --p-advance and
// --epsilon to `options` (unset flags keep its values). Throws InputError for an unknown
// likelihood name; the values are checked by PipelineSettings::Check().
void ApplyLearningArgs(const Args& args, PipelineSettings& settings);

// `own` followed by the options ApplyLearningArgs reads (demo and study declare them all).
std::vector<OptionSpec> WithLearningOptions(std::vector<OptionSpec> own);

// `own` followed by the synthesis rule flags (synthesis_arguments.h) and the mapping flags
// --min-track, --features-per-bucket, --max-features, --min-parallax and the flow-point flags,
// which ApplySettingsArgs (settings_arguments.h) applies to the tree: the views and the map of
// `demo` and `study` are built with the same flags as `generate`, `synth` and `map`.
std::vector<OptionSpec> WithExperimentBuildOptions(std::vector<OptionSpec> own);

}  // namespace viewseq::cli
