#include "app/cli/command_demo_args.h"

#include <string>

#include "engine/core/error.h"

namespace viewseq::cli {

void ApplyLearningArgs(const Args& args, ExperimentOptions& o) {
  o.recognizer_jitter_copies =
      static_cast<int>(args.GetInt("jitter-copies", o.recognizer_jitter_copies));
  if (args.Has("stratified-folds")) o.recognizer.group_folds = false;
  if (auto p = args.Get("recognizer-poses")) o.recognizer_poses = *p;
  if (auto l = args.Get("likelihood")) {
    if (*l == "probability") {
      o.location.likelihood = LikelihoodSource::kProbability;
    } else if (*l == "decision") {
      o.location.likelihood = LikelihoodSource::kDecision;
    } else {
      throw InputError("unknown likelihood '" + *l + "' (probability, decision)");
    }
  }
  o.filter.p_stay = args.GetDouble("p-stay", o.filter.p_stay);
  o.filter.p_advance = args.GetDouble("p-advance", o.filter.p_advance);
  o.filter.nonzero_epsilon = args.GetDouble("epsilon", o.filter.nonzero_epsilon);
}

}  // namespace viewseq::cli
