#include "app/cli/command_demo_args.h"

#include <string>

#include "app/cli/flow_point_arguments.h"
#include "app/cli/synthesis_arguments.h"
#include "engine/core/error.h"

namespace viewseq::cli {

void ApplyLearningArgs(const Args& args, PipelineSettings& o) {
  o.experiment.recognizer_jitter_copies =
      static_cast<int>(args.GetInt("jitter-copies", o.experiment.recognizer_jitter_copies));
  if (args.Has("stratified-folds")) o.recognizer.group_folds = false;
  if (auto p = args.Get("recognizer-poses")) o.experiment.recognizer_poses = *p;
  if (auto l = args.Get("likelihood")) {
    if (*l == "probability") {
      o.location.likelihood = LikelihoodSource::kProbability;
    } else if (*l == "decision") {
      o.location.likelihood = LikelihoodSource::kDecision;
    } else {
      throw UsageError("--likelihood " + *l + ": unknown likelihood (probability, decision)");
    }
  }
  o.filter.p_stay = args.GetDouble("p-stay", o.filter.p_stay);
  o.filter.p_advance = args.GetDouble("p-advance", o.filter.p_advance);
  o.filter.nonzero_epsilon = args.GetDouble("epsilon", o.filter.nonzero_epsilon);
}

std::vector<OptionSpec> WithLearningOptions(std::vector<OptionSpec> own) {
  const std::vector<OptionSpec> learning = {
      {"jitter-copies", "N", "photometrically jittered copies per recogniser image", "2"},
      {"stratified-folds", "", "recogniser cross-validation by random folds, not by condition", ""},
      {"recognizer-poses", "NAME",
       "recogniser images: campus (anywhere 5 m or more from the test route) or acquisition "
       "(the acquisition road only)",
       "campus"},
      {"likelihood", "NAME", "location-SVM output as likelihood: probability or decision",
       "probability"},
      {"p-stay", "P", "Markov motion model: probability of staying", "0.6"},
      {"p-advance", "P", "Markov motion model: probability of moving to the next location", "0.38"},
      {"epsilon", "E", "belief above which a location counts as non-zero", "0.001"}};
  own.insert(own.end(), learning.begin(), learning.end());
  return own;
}

std::vector<OptionSpec> WithExperimentBuildOptions(std::vector<OptionSpec> own) {
  const std::vector<OptionSpec> mapping = {
      {"min-track", "N", "map: frames a feature must be tracked to be triangulated", "3"},
      {"features-per-bucket", "N", "map: corners per detection cell", "24"},
      {"max-features", "N", "map: tracked features at most", "4000"},
      {"min-parallax", "DEG", "map: parallax a point needs between its two rays", "2"},
  };
  own.insert(own.end(), mapping.begin(), mapping.end());
  return WithSynthesisRuleOptions(WithFlowPointOptions(std::move(own)));
}

}  // namespace viewseq::cli
