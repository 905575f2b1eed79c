// Learning and filter settings shared by `viewseq demo` and `viewseq evaluate`.
#pragma once

#include "app/cli/command.h"
#include "engine/localization/experiment.h"

namespace viewseq::cli {

// Applies --jitter-copies, --stratified-folds, --recognizer-poses (demo only), --likelihood,
// --p-stay, --p-advance and
// --epsilon to `options` (unset flags keep its values). Throws InputError for an unknown
// likelihood name; the values are checked by ExperimentOptions::Check().
void ApplyLearningArgs(const Args& args, ExperimentOptions& options);

}  // namespace viewseq::cli
