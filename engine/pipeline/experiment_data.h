#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/pipeline/experiment.h"

// The part of the experiment shared by RunExperiment and EvaluateRoute: everything after the
// images exist. Private to the localization module.
namespace viewseq {

struct LabelledImage {
  cv::Mat image;   // CV_8UC3
  cv::Mat labels;  // CV_8UC1 ObjectClass ids; may be empty
  int group = 0;   // recogniser images: index of the condition it was rendered under
};

struct ExperimentData {
  Camera camera;
  // views[method][location][view]: the training views of every location per method.
  std::array<std::vector<std::vector<LabelledImage>>, kViewMethodCount> views;
  std::array<bool, kViewMethodCount> has_method = {true, true, true};
  std::vector<cv::Mat> test_inputs;  // in route order
  std::vector<int> test_true_location;
  std::vector<cv::Mat> test_labels;             // renderer labels of the test inputs, or empty
  std::vector<LabelledImage> recognizer_train;  // label images that train the recogniser
  std::vector<LabelledImage> recognizer_test;   // held-out condition (may be empty)
  std::shared_ptr<ObjectRecognizer> given_recognizer;  // use instead of training one
  // Distance of each location from the acquisition trajectory (chooses the pictures' A, B,
  // C: nearest, middle, farthest); empty = first, middle, last location.
  std::vector<double> distance_to_acquisition_m;
};

// Trains the recogniser (unless given) and the location SVMs of each method, runs the Markov
// filter over the test inputs and fills the report's figures; with options.sensitivity also
// the sensitivity table. `stage_done(name)` is called at the end of each stage (timings).
// Throws InputError (a location without views, mismatched grids), ComputationError,
// CancelledError.
void RunLearningAndEvaluation(const ExperimentData& data, const ExperimentOptions& options,
                              ExperimentReport& report, const Progress& progress,
                              const std::function<void(const std::string&)>& stage_done);

}  // namespace viewseq
