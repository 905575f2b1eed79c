#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/progress.h"

struct svm_model;

namespace viewseq {

// Training settings of an RBF-kernel C-SVC (libsvm). C and gamma are chosen by k-fold
// cross-validation over a log2 grid unless `cross_validate` is off.
struct SvmTrainOptions {
  bool cross_validate = true;
  int folds = 3;
  std::vector<double> log2_c = {-1, 1, 3, 5, 7};         // grid for C = 2^x
  std::vector<double> log2_gamma = {-7, -5, -3, -1, 1};  // grid for gamma = 2^x
  double c = 8.0;                                        // used when cross_validate is off
  double gamma = 0.125;       // used when cross_validate is off; <= 0 means 1 / dimension
  bool probability = true;    // fit Platt probabilities (svm_predict_probability)
  int max_cv_samples = 3000;  // cross-validation runs on a random subset of at most this many
  double cache_mb = 100;
  double epsilon = 1e-3;         // libsvm stopping tolerance
  bool balance_classes = false;  // weight classes by inverse frequency
  unsigned long long seed = 1;   // subset choice and libsvm's own rand()

  void Check() const;
  nlohmann::json ToJson() const;
};

// What cross-validation chose.
struct SvmSelection {
  double c = 0;
  double gamma = 0;
  double cv_accuracy = 0;    // fraction correct in cross-validation, 0 when not run
  bool group_folds = false;  // folds were whole groups (leave one group out)
};

// A trained libsvm model (RAII owner of svm_model). Labels are arbitrary integers. Move-only.
// Thread-safe for concurrent prediction.
class SvmClassifier {
 public:
  SvmClassifier();
  ~SvmClassifier();
  SvmClassifier(SvmClassifier&&) noexcept;
  SvmClassifier& operator=(SvmClassifier&&) noexcept;
  SvmClassifier(const SvmClassifier&) = delete;
  SvmClassifier& operator=(const SvmClassifier&) = delete;

  // Trains on rows (already scaled) with integer labels; needs at least two distinct
  // labels. Throws ComputationError otherwise, OptionsError for bad options,
  // CancelledError from `progress`. `groups` (empty, or one id per row) says where each row
  // came from (e.g. the lighting condition of its image): with two or more distinct groups,
  // cross-validation holds out one group per fold instead of stratified random folds, so
  // that C and gamma are chosen for data unlike the training data rather than for more of
  // the same.
  static SvmClassifier Train(const std::vector<std::vector<double>>& rows,
                             const std::vector<int>& labels, const SvmTrainOptions& options,
                             const Progress& progress = Progress(),
                             const std::vector<int>& groups = {});

  bool IsTrained() const { return model_ != nullptr; }
  int Dimension() const { return dimension_; }
  const SvmSelection& selection() const { return selection_; }
  // Labels in libsvm's internal order (the order of Probabilities()).
  const std::vector<int>& labels() const { return labels_; }
  bool HasProbability() const;

  int Predict(const std::vector<double>& row) const;
  // Probability per label in labels() order; requires HasProbability().
  std::vector<double> Probabilities(const std::vector<double>& row) const;
  // Probability of `label` (0 when the model does not know the label).
  double ProbabilityOf(const std::vector<double>& row, int label) const;
  // Binary models: decision value oriented so that positive favours `positive_label`.
  double DecisionValue(const std::vector<double>& row, int positive_label) const;

  // libsvm text model format. Save writes atomically; Load throws InputError naming the
  // file when it is missing or not a libsvm model.
  void Save(const std::filesystem::path& path) const;
  static SvmClassifier Load(const std::filesystem::path& path, int dimension);

 private:
  struct ModelDeleter {
    void operator()(svm_model* model) const;
  };
  std::unique_ptr<svm_model, ModelDeleter> model_;
  int dimension_ = 0;
  SvmSelection selection_;
  std::vector<int> labels_;
  // Nodes of the training problem: a model trained in memory points into them.
  std::shared_ptr<void> training_nodes_;
  void CacheLabels();
};

}  // namespace viewseq
