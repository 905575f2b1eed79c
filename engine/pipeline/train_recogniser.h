#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/object_class.h"
#include "engine/core/progress.h"
#include "engine/pipeline/pipeline_settings.h"
#include "engine/recognition/object_recognizer.h"
#include "engine/recognition/window_features.h"

namespace viewseq {

// Per-class figures of a trained object recogniser, as the training job reports them.
struct RecogniserTrainingReport {
  struct ClassFigures {
    ObjectClass object_class = ObjectClass::kVoid;
    int windows = 0;  // labelled windows of this class in the evaluation split
    int correct = 0;
    double accuracy = 0;  // correct / windows, 0..1
  };
  int images = 0;
  int training_windows = 0;
  int evaluation_windows = 0;
  double overall_accuracy = 0;
  std::vector<ClassFigures> classes;
  std::filesystem::path model_path;  // where the trained recogniser was saved (if any)
};

// Formats the report as plain text lines (the job's report dialog and the log).
std::string FormatTrainingReport(const RecogniserTrainingReport& report);

struct RecogniserTrainingOptions {
  ObjectRecognizerOptions recognizer;
  FeatureOptions features;
  // Share of each class's labelled windows held out for the per-class accuracy (stratified,
  // seeded); the final model is trained on the rest.
  double evaluation_fraction = 0.25;
  std::uint64_t seed = 1;
  std::filesystem::path model_path;  // where to save the model; empty = not saved

  // Throws OptionsError naming the field.
  void Check() const;
};

// The training options of the pipeline's tree: its `recognizer` and `features` sections and
// the experiment's seed; `model_path` as given.
RecogniserTrainingOptions RecogniserTrainingOptionsFor(const PipelineSettings& settings,
                                                       const std::filesystem::path& model_path);

// The training job of the labelling tool: reads the labelled windows of every window-label
// file (images from each file's folder), trains an object recogniser on a stratified split and
// reports per-class accuracy on the held-out windows; saves the model (atomically, per file)
// when a path is given. Throws InputError (no file, bad file, image missing, grids differ),
// ComputationError (fewer than two classes labelled), OptionsError, CancelledError, IoError.
// `trained` (optional) receives the recogniser.
RecogniserTrainingReport TrainRecogniserFromLabelFiles(
    const std::vector<std::filesystem::path>& label_files, const RecogniserTrainingOptions& options,
    const Progress& progress, ObjectRecognizer* trained = nullptr);

}  // namespace viewseq
