#include "engine/pipeline/view_discrimination.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/core/error.h"

namespace viewseq {
namespace {

constexpr double kNone = -1.0;  // no comparable view

// Share of windows with equal recognised classes; kNone when the window counts differ.
double Agreement(const std::vector<WindowRecognition>& a, const std::vector<WindowRecognition>& b) {
  if (a.empty() || a.size() != b.size()) return kNone;
  int equal = 0;
  for (std::size_t w = 0; w < a.size(); ++w) equal += a[w].label == b[w].label;
  return static_cast<double>(equal) / static_cast<double>(a.size());
}

double BestAgreement(const std::vector<WindowRecognition>& input,
                     const std::vector<std::vector<WindowRecognition>>& location_views) {
  double best = kNone;
  for (const auto& view : location_views) best = std::max(best, Agreement(input, view));
  return best;
}

}  // namespace

nlohmann::json ViewDiscrimination::ToJson() const {
  auto number = [](double v) {
    return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
  };
  return {{"inputs", inputs},
          {"nearest_view_accuracy", number(nearest_view_accuracy)},
          {"nearest_previous", nearest_previous},
          {"nearest_next", nearest_next},
          {"nearest_elsewhere", nearest_elsewhere},
          {"own_agreement", number(own_agreement)},
          {"neighbour_agreement", number(neighbour_agreement)}};
}

ViewDiscrimination MeasureViewDiscrimination(
    const std::vector<std::vector<WindowRecognition>>& tests, const std::vector<int>& true_location,
    const std::vector<std::vector<std::vector<WindowRecognition>>>& views) {
  if (tests.size() != true_location.size()) {
    throw InputError("view discrimination: " + std::to_string(tests.size()) + " inputs but " +
                     std::to_string(true_location.size()) + " true locations");
  }
  const int locations = static_cast<int>(views.size());
  ViewDiscrimination out;
  int correct = 0;
  double own_sum = 0, neighbour_sum = 0;
  int neighbour_inputs = 0;
  std::vector<double> best(static_cast<std::size_t>(locations));
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const int truth = true_location[i];
    if (truth < 0 || truth >= locations) continue;
    for (int l = 0; l < locations; ++l) best[l] = BestAgreement(tests[i], views[l]);
    if (best[truth] == kNone) continue;
    ++out.inputs;
    own_sum += best[truth];
    double neighbour = kNone;
    if (truth > 0) neighbour = std::max(neighbour, best[truth - 1]);
    if (truth + 1 < locations) neighbour = std::max(neighbour, best[truth + 1]);
    if (neighbour != kNone) {
      neighbour_sum += neighbour;
      ++neighbour_inputs;
    }
    double others = kNone;
    for (int l = 0; l < locations; ++l) {
      if (l != truth) others = std::max(others, best[l]);
    }
    // A miss is put where the most alike view is; on a tie the neighbours come first.
    if (best[truth] > others) {
      ++correct;
    } else if (truth > 0 && best[truth - 1] == others) {
      ++out.nearest_previous;
    } else if (truth + 1 < locations && best[truth + 1] == others) {
      ++out.nearest_next;
    } else {
      ++out.nearest_elsewhere;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.nearest_view_accuracy = out.inputs > 0 ? 100.0 * correct / out.inputs : nan;
  out.own_agreement = out.inputs > 0 ? own_sum / out.inputs : nan;
  out.neighbour_agreement = neighbour_inputs > 0 ? neighbour_sum / neighbour_inputs : nan;
  return out;
}

}  // namespace viewseq
