#pragma once

#include <vector>

#include <nlohmann/json.hpp>

namespace viewseq {

// Results of one location over its evaluated inputs.
struct LocationResult {
  int location = 0;
  int inputs = 0;
  int recognized = 0;      // inputs whose true location had non-zero belief
  int highest = 0;         // inputs whose true location had the highest belief
  double mean_belief = 0;  // mean belief of the true location
};

// The paper's two criteria (Sec. V-B) over every evaluated input, in percent.
struct LocalizationMetrics {
  double recognition_rate = 0;    // true location among those with belief > epsilon
  double highest_score_rate = 0;  // true location has the highest belief (ties: counts only
                                  // if it is the single highest)
  int inputs = 0;
  std::vector<LocationResult> per_location;

  nlohmann::json ToJson() const;
};

// Scores a belief sequence: `beliefs[i]` is the normalised belief after input i and
// `true_location[i]` its true location. Throws InputError when sizes differ or a location is
// out of range.
LocalizationMetrics ComputeLocalizationMetrics(const std::vector<std::vector<double>>& beliefs,
                                               const std::vector<int>& true_location,
                                               int location_count, double nonzero_epsilon);

}  // namespace viewseq
