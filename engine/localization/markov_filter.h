#pragma once

#include <vector>

#include <nlohmann/json.hpp>

namespace viewseq {

struct MarkovFilterOptions {
  // Motion model over the route's locations in order: between two inputs the robot stays at
  // its location with p_stay, moves on to the next with p_advance, and the rest (1 - p_stay -
  // p_advance) is spread evenly over the other locations, so that a lost robot can recover.
  double p_stay = 0.6;
  double p_advance = 0.38;
  // Likelihoods are floored at this value so that one bad measurement cannot erase a
  // location's belief for ever.
  double likelihood_floor = 1e-6;
  // A location's belief counts as "non-zero" (recognition rate) when it exceeds this.
  double nonzero_epsilon = 1e-3;
  bool wrap_around = false;  // the last location advances to the first (closed routes)

  void Check() const;
  nlohmann::json ToJson() const;
};

// Markov localization over a discrete set of route locations (the paper's Sec. II):
// predict with the motion model, multiply by the measurement likelihoods, normalise.
class MarkovFilter {
 public:
  // Uniform initial belief over `location_count` (>= 1) locations.
  MarkovFilter(int location_count, const MarkovFilterOptions& options);

  // Sets the belief to uniform again.
  void Reset();
  // Sets the belief (normalised here; throws InputError when size or values are bad).
  void SetBelief(const std::vector<double>& belief);
  // Applies the motion model once.
  void Predict();
  // Multiplies by the likelihoods (one per location, floored) and normalises. Throws
  // InputError when the size differs.
  void Correct(const std::vector<double>& likelihoods);
  // Predict() then Correct(): one input of the sequence. The first call after construction
  // or Reset() skips the prediction.
  void Step(const std::vector<double>& likelihoods);

  const std::vector<double>& belief() const { return belief_; }
  int LocationCount() const { return static_cast<int>(belief_.size()); }
  const MarkovFilterOptions& options() const { return options_; }

 private:
  MarkovFilterOptions options_;
  std::vector<double> belief_;
  bool first_step_ = true;
};

}  // namespace viewseq
