#include "engine/localization/markov_filter.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/core/options.h"

namespace viewseq {

void MarkovFilterOptions::Check() const {
  CheckOption(p_stay >= 0 && p_advance >= 0 && p_stay + p_advance <= 1.0 + 1e-12,
              "p_stay/p_advance", "must be non-negative with p_stay + p_advance <= 1");
  CheckOption(likelihood_floor > 0 && likelihood_floor < 1, "likelihood_floor",
              "must be in (0, 1)");
  CheckOption(nonzero_epsilon > 0 && nonzero_epsilon < 1, "nonzero_epsilon", "must be in (0, 1)");
}

nlohmann::json MarkovFilterOptions::ToJson() const {
  return {{"p_stay", p_stay},
          {"p_advance", p_advance},
          {"p_other", std::max(0.0, 1.0 - p_stay - p_advance)},
          {"likelihood_floor", likelihood_floor},
          {"nonzero_epsilon", nonzero_epsilon},
          {"wrap_around", wrap_around}};
}

MarkovFilter::MarkovFilter(int location_count, const MarkovFilterOptions& options)
    : options_(options) {
  options_.Check();
  if (location_count < 1) throw InputError("the Markov filter needs at least one location");
  belief_.assign(location_count, 1.0 / location_count);
}

void MarkovFilter::Reset() {
  std::fill(belief_.begin(), belief_.end(), 1.0 / belief_.size());
  first_step_ = true;
}

void MarkovFilter::SetBelief(const std::vector<double>& belief) {
  if (belief.size() != belief_.size()) {
    throw InputError("belief has " + std::to_string(belief.size()) + " values for " +
                     std::to_string(belief_.size()) + " locations");
  }
  double sum = 0;
  for (double b : belief) {
    if (!std::isfinite(b) || b < 0) throw InputError("belief values must be finite and >= 0");
    sum += b;
  }
  if (sum <= 0) throw InputError("belief must not be all zero");
  for (std::size_t i = 0; i < belief.size(); ++i) belief_[i] = belief[i] / sum;
}

void MarkovFilter::Predict() {
  const int n = LocationCount();
  if (n == 1) return;
  const double p_other = std::max(0.0, 1.0 - options_.p_stay - options_.p_advance);
  std::vector<double> next(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double b = belief_[i];
    int target = i + 1;
    const bool can_advance = target < n || options_.wrap_around;
    if (target >= n) target = 0;
    // At the end of an open route there is nowhere to advance: the robot stays.
    const double stay = can_advance ? options_.p_stay : options_.p_stay + options_.p_advance;
    next[i] += b * stay;
    if (can_advance) next[target] += b * options_.p_advance;
    if (p_other > 0) {
      const double share = b * p_other / (n - 1);
      for (int j = 0; j < n; ++j) {
        if (j != i) next[j] += share;
      }
    }
  }
  double sum = 0;
  for (double v : next) sum += v;
  for (int i = 0; i < n; ++i) belief_[i] = next[i] / sum;
}

void MarkovFilter::Correct(const std::vector<double>& likelihoods) {
  if (likelihoods.size() != belief_.size()) {
    throw InputError("got " + std::to_string(likelihoods.size()) + " likelihoods for " +
                     std::to_string(belief_.size()) + " locations");
  }
  double sum = 0;
  for (std::size_t i = 0; i < belief_.size(); ++i) {
    double l = likelihoods[i];
    if (!std::isfinite(l)) throw InputError("likelihoods must be finite");
    l = std::max(l, options_.likelihood_floor);
    belief_[i] *= l;
    sum += belief_[i];
  }
  if (sum <= 0 || !std::isfinite(sum)) {
    Reset();
    return;
  }
  for (double& b : belief_) b /= sum;
}

void MarkovFilter::Step(const std::vector<double>& likelihoods) {
  if (!first_step_) Predict();
  first_step_ = false;
  Correct(likelihoods);
}

}  // namespace viewseq
