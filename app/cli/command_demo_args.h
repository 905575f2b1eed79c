// Learning and filter settings shared by `viewseq demo` and `viewseq evaluate`.
#pragma once

#include <vector>

#include "app/cli/command.h"
#include "engine/localization/experiment.h"

namespace viewseq::cli {

// Applies --jitter-copies, --stratified-folds, --recognizer-poses (demo only), --likelihood,
// --p-stay, --p-advance and
// --epsilon to `options` (unset flags keep its values). Throws InputError for an unknown
// likelihood name; the values are checked by ExperimentOptions::Check().
void ApplyLearningArgs(const Args& args, ExperimentOptions& options);

// `own` followed by the options ApplyLearningArgs reads (demo and study declare them all).
std::vector<OptionSpec> WithLearningOptions(std::vector<OptionSpec> own);

// Applies the synthesis rule flags (synthesis_arguments.h) to options.synthesis and the mapping
// flags --min-track, --features-per-bucket, --max-features, --min-parallax to options.mapping:
// the views and the map of `demo` and `study` are built with the same flags as `generate`,
// `synth` and `map`.
void ApplyExperimentBuildArgs(const Args& args, ExperimentOptions& options);
// `own` followed by the options ApplyExperimentBuildArgs reads.
std::vector<OptionSpec> WithExperimentBuildOptions(std::vector<OptionSpec> own);

}  // namespace viewseq::cli
