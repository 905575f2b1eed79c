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

}  // namespace viewseq::cli
