#include "engine/localization/localization_metrics.h"

#include "engine/core/error.h"

namespace viewseq {

nlohmann::json LocalizationMetrics::ToJson() const {
  nlohmann::json per = nlohmann::json::array();
  for (const LocationResult& r : per_location) {
    per.push_back({{"location", r.location},
                   {"inputs", r.inputs},
                   {"recognized", r.recognized},
                   {"highest", r.highest},
                   {"mean_belief", r.mean_belief}});
  }
  return {{"recognition_rate", recognition_rate},
          {"highest_score_rate", highest_score_rate},
          {"inputs", inputs},
          {"per_location", per}};
}

LocalizationMetrics ComputeLocalizationMetrics(const std::vector<std::vector<double>>& beliefs,
                                               const std::vector<int>& true_location,
                                               int location_count, double nonzero_epsilon) {
  if (beliefs.size() != true_location.size()) {
    throw InputError("metrics need one true location per belief (" +
                     std::to_string(beliefs.size()) + " beliefs, " +
                     std::to_string(true_location.size()) + " locations)");
  }
  LocalizationMetrics m;
  m.per_location.resize(location_count);
  for (int l = 0; l < location_count; ++l) m.per_location[l].location = l;
  int recognized = 0, highest = 0;
  for (std::size_t i = 0; i < beliefs.size(); ++i) {
    const std::vector<double>& b = beliefs[i];
    const int t = true_location[i];
    if (static_cast<int>(b.size()) != location_count) {
      throw InputError("belief " + std::to_string(i) + " has " + std::to_string(b.size()) +
                       " values for " + std::to_string(location_count) + " locations");
    }
    if (t < 0 || t >= location_count) {
      throw InputError("true location " + std::to_string(t) + " of input " + std::to_string(i) +
                       " is out of range");
    }
    LocationResult& r = m.per_location[t];
    ++r.inputs;
    r.mean_belief += b[t];
    const bool is_recognized = b[t] > nonzero_epsilon;
    bool is_highest = true;
    for (int l = 0; l < location_count; ++l) {
      if (l != t && b[l] >= b[t]) is_highest = false;
    }
    r.recognized += is_recognized;
    r.highest += is_highest;
    recognized += is_recognized;
    highest += is_highest;
  }
  for (LocationResult& r : m.per_location) {
    if (r.inputs > 0) r.mean_belief /= r.inputs;
  }
  m.inputs = static_cast<int>(beliefs.size());
  if (m.inputs > 0) {
    m.recognition_rate = 100.0 * recognized / m.inputs;
    m.highest_score_rate = 100.0 * highest / m.inputs;
  }
  return m;
}

}  // namespace viewseq
