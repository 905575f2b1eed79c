#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/progress.h"
#include "engine/recognition/object_recognizer.h"
#include "engine/recognition/svm_classifier.h"
#include "engine/recognition/window_grid.h"

namespace viewseq {

// How a view's window labels become the input vector of the location SVMs.
enum class LocationEncoding {
  kOneHot,         // per window, 1 for its class and 0 for the others (the paper's labels)
  kProbabilities,  // per window, the recogniser's class probabilities
};
const char* LocationEncodingName(LocationEncoding encoding);
// Throws InputError for an unknown name ("onehot", "probabilities").
LocationEncoding LocationEncodingFromName(const std::string& name);

// The location-SVM input of one view: windows x classes values in window order.
std::vector<double> EncodeView(const std::vector<WindowRecognition>& windows,
                               LocationEncoding encoding);

// How SVM outputs become measurement likelihoods of the Markov filter.
enum class LikelihoodSource {
  kProbability,  // Platt probability of the positive class
  kDecision,     // logistic of the decision value: 1 / (1 + exp(-decision_scale * f))
};

struct LocationModelsOptions {
  LocationEncoding encoding = LocationEncoding::kOneHot;
  LikelihoodSource likelihood = LikelihoodSource::kProbability;
  double decision_scale = 2.0;  // slope of the logistic for kDecision
  // Training uses a fixed C and gamma by default: with 5 positives per location, 3-fold
  // cross-validation has too few positives per fold to choose reliably.
  SvmTrainOptions svm = [] {
    SvmTrainOptions o;
    o.cross_validate = false;
    o.c = 4.0;
    o.gamma = 0;  // 1 / dimension
    o.probability = true;
    o.balance_classes = true;
    return o;
  }();

  void Check() const;
  nlohmann::json ToJson() const;
};

// The paper's second stage: one binary RBF SVM per location, trained with the views of that
// location as positives and the views of every other location as negatives.
class LocationModels {
 public:
  LocationModels() = default;

  // `views[l]` holds the encoded views (EncodeView) of location l, normally five consecutive
  // views centred on it. Needs at least two locations; throws InputError naming the location
  // when one has no views, ComputationError when vectors differ in size, CancelledError.
  static LocationModels Train(const std::vector<std::vector<std::vector<double>>>& views,
                              const WindowGrid& grid, const LocationModelsOptions& options,
                              const Progress& progress = Progress());

  int LocationCount() const { return static_cast<int>(svms_.size()); }
  int Dimension() const { return dimension_; }
  const WindowGrid& grid() const { return grid_; }
  const LocationModelsOptions& options() const { return options_; }
  const SvmClassifier& svm(int location) const { return svms_.at(location); }

  // Measurement likelihood in (0, 1) of each location for one encoded view. Throws
  // InputError when the vector does not have Dimension() values.
  std::vector<double> Likelihoods(const std::vector<double>& encoded_view) const;

  // Writes `dir`/location_NN.model (libsvm text) and `dir`/locations.json (count, grid,
  // encoding, likelihood mapping, dimension); atomically per file. Throws IoError.
  void Save(const std::filesystem::path& dir) const;
  // Throws InputError naming the file when locations.json or a model is missing or corrupt.
  static LocationModels Load(const std::filesystem::path& dir);
  nlohmann::json MetadataJson() const;

 private:
  WindowGrid grid_;
  LocationModelsOptions options_;
  int dimension_ = 0;
  std::vector<SvmClassifier> svms_;
};

}  // namespace viewseq
