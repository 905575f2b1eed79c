#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/core/object_class.h"
#include "engine/core/progress.h"
#include "engine/recognition/svm_classifier.h"
#include "engine/recognition/training_set.h"
#include "engine/recognition/window_features.h"
#include "engine/recognition/window_grid.h"

namespace viewseq {

// The classification of one window: the most probable class and the probability of each
// class (index i = kObjectClasses[i], i.e. sky, tree, building, uniform, other).
struct WindowRecognition {
  ObjectClass label = ObjectClass::kVoid;
  std::array<double, kObjectClassCount> probabilities{};
};

struct ObjectRecognizerOptions {
  SvmTrainOptions svm;              // RBF C-SVC, C and gamma by cross-validation
  int max_training_samples = 4000;  // random subset per training (class-stratified)
  // When the samples come from two or more groups (WindowSample::group, e.g. lighting
  // conditions), cross-validation holds out one group per fold: C and gamma are then chosen
  // for a condition the model has not seen, which is what the recogniser faces at run time.
  bool group_folds = true;

  void Check() const;
  nlohmann::json ToJson() const;
};

// The paper's first stage: one multi-class RBF SVM (libsvm, one-vs-one with Platt
// probabilities) over window features, with the feature scaling fitted on the training set.
class ObjectRecognizer {
 public:
  ObjectRecognizer() = default;

  // Trains from a set with at least two classes. Throws ComputationError when the set has
  // fewer, OptionsError, CancelledError.
  static ObjectRecognizer Train(const WindowTrainingSet& set,
                                const ObjectRecognizerOptions& options,
                                const Progress& progress = Progress());

  bool IsTrained() const { return svm_.IsTrained(); }
  const WindowGrid& grid() const { return grid_; }
  const FeatureOptions& features() const { return features_; }
  const FeatureScaling& scaling() const { return scaling_; }
  const SvmClassifier& svm() const { return svm_; }

  // Classifies every window of `image_bgr`. Throws InputError when the image size does not
  // match the model's grid (the message names both).
  std::vector<WindowRecognition> RecognizeWindows(const cv::Mat& image_bgr) const;
  // Classifies one unscaled feature vector.
  WindowRecognition RecognizeFeatures(const std::vector<double>& features) const;

  // Writes `model_path` (libsvm text model) and `model_path` + ".json" (grid, features,
  // scaling, chosen C/gamma), both atomically. Throws IoError.
  void Save(const std::filesystem::path& model_path) const;
  // Reads both files; throws InputError naming the file and field when either is missing or
  // corrupt, or when the JSON and the model disagree on the dimension.
  static ObjectRecognizer Load(const std::filesystem::path& model_path);
  nlohmann::json MetadataJson() const;

 private:
  WindowGrid grid_;
  FeatureOptions features_;
  FeatureScaling scaling_;
  SvmClassifier svm_;
};

// Per-class precision/recall and the confusion matrix of a recogniser on held-out windows.
struct RecognitionEvaluation {
  // confusion[t][p]: windows of true class t predicted as p; indices 0..4 = kObjectClasses.
  std::array<std::array<int, kObjectClassCount>, kObjectClassCount> confusion{};
  std::array<double, kObjectClassCount> precision{};  // NaN when nothing was predicted as it
  std::array<double, kObjectClassCount> recall{};     // NaN when the class is absent
  std::array<int, kObjectClassCount> support{};
  double accuracy = 0;  // fraction of windows correct
  int total = 0;

  nlohmann::json ToJson() const;
};

// Classifies every sample of `test` (which must use the recogniser's grid and features;
// InputError otherwise) and tallies the confusion matrix.
RecognitionEvaluation EvaluateRecognizer(const ObjectRecognizer& recognizer,
                                         const WindowTrainingSet& test);

// Index 0..4 of a class in kObjectClasses (kVoid -> -1).
constexpr int ObjectClassIndex(ObjectClass c) {
  return c == ObjectClass::kVoid ? -1 : static_cast<int>(c) - 1;
}

}  // namespace viewseq
