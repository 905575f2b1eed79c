#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/localization/localization_metrics.h"
#include "engine/localization/location_models.h"
#include "engine/localization/markov_filter.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/recognition/object_recognizer.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"
#include "engine/synthesis/synthesis_options.h"

namespace viewseq {

// The three kinds of view sequence the paper compares (Table I).
enum class ViewMethod { kActual = 0, kProposed = 1, kScaling = 2 };
constexpr int kViewMethodCount = 3;
const char* ViewMethodName(ViewMethod method);  // "actual", "proposed", "scaling"

// Options of the paper's experiment (Sec. V), run from nothing by RunExperiment.
struct ExperimentOptions {
  std::uint64_t seed = 1;
  bool quick = false;    // small images and few frames (the test and `demo --quick`)
  int view_width = 320;  // pinhole views of the locations and of the test inputs
  int view_height = 240;
  double view_hfov_deg = 80;
  int window_px = 20;          // object-recognition window size
  int acquisition_frames = 0;  // 0 = the whole acquisition road
  // The simulated omnidirectional acquisition camera (equirectangular, width = 2 x height)
  // and the distance driven between its frames.
  int acquisition_width = 1024;
  int acquisition_height = 512;
  double acquisition_spacing_m = 0.3;
  // How the proposed views are generated (`--method`): ours (the library defaults) or the
  // paper's method.
  SynthesisMethod synthesis_method = SynthesisMethod::kOurs;
  // The synthesis settings of `ours` (the library defaults, changed by the synthesis flags of
  // demo and study); `paper` applies the paper's rules over them. The camera and window size
  // always come from the view fields above.
  SynthesisOptions synthesis;
  // The scaling baseline (the library defaults); its camera and window size come from the
  // view fields above.
  ScalingOptions scaling;
  // Map building of the acquisition (the library defaults, changed by the mapping flags).
  MappingOptions mapping;
  FeatureOptions features;
  ObjectRecognizerOptions recognizer;
  LocationModelsOptions location;
  MarkovFilterOptions filter;
  PlacementOptions placement;
  // Conditions whose rendered label images train the object recogniser, and the held-out
  // condition on which its precision/recall is reported.
  std::vector<std::string> recognizer_conditions = {"acquisition", "test-b"};
  std::string recognizer_test_condition = "test-a";
  // Where the recogniser images are taken: "acquisition" (random headings along the
  // acquisition road only) or "campus" (random positions and headings anywhere on the campus
  // outside buildings and crowns, but at least `recognizer_route_clearance_m` from the test
  // route, whose views are never used). The road alone never shows the square's paving up
  // close, which a road-only recogniser then reads as building.
  std::string recognizer_poses = "campus";
  double recognizer_route_clearance_m = 5.0;
  int recognizer_images_per_condition = 12;
  // Photometrically jittered copies of every recogniser image added to its training set (0 =
  // none): the training conditions are only two days, and a recogniser that learns their
  // colours misreads the light of any other (on test-a, a grey overcast sky as building).
  int recognizer_jitter_copies = 2;
  PhotometricJitter recognizer_jitter;
  // The evaluation traversal: condition, lateral offset, heading jitter, inputs per location
  // (spaced `input_spacing_m` along the heading, centred on the location).
  std::string test_condition = "test-a";
  double test_lateral_offset_m = 0.3;
  double test_heading_jitter_deg = 2.0;
  int inputs_per_location = 5;
  double input_spacing_m = 0.3;
  // Index of the location whose actual view is the scaling source (the paper's A), and the
  // three locations shown in the pictures (-1 = chosen automatically).
  int scaling_source_location = -1;
  std::array<int, 3> picture_locations = {-1, -1, -1};
  // Also run the sensitivity table (window size, feature set, encoding) on the same data.
  bool sensitivity = false;

  void Check() const;
  nlohmann::json ToJson() const;
  // The quick preset: small images, few frames (finishes within 90 s on two cores).
  static ExperimentOptions Quick();
};

// One stage of the experiment and its wall time.
struct StageTiming {
  std::string stage;
  double seconds = 0;
};

// The outcome of one method (a column of Table I).
struct MethodResult {
  ViewMethod method = ViewMethod::kActual;
  LocalizationMetrics metrics;
  // Belief after each evaluated input (inputs x locations) and each input's true location.
  std::vector<std::vector<double>> beliefs;
  std::vector<int> true_location;
  // The location SVMs' raw likelihoods of each input (inputs x locations), before the filter.
  std::vector<std::vector<double>> likelihoods;
  // Per-input argmax of the raw SVM likelihoods, without the filter (for the report).
  double single_view_accuracy = 0;
  // The highest-score rate with the location SVMs trained again on other draws of the folds
  // of libsvm's probability fit (kFoldDraws in all, this result's own first; empty when not
  // measured): how much of the figure is the folds' luck.
  std::vector<double> highest_score_rate_over_fold_draws;
  std::shared_ptr<LocationModels> models;
  // Training views per location (five consecutive views) and their window recognitions.
  std::vector<std::vector<cv::Mat>> views;
  std::vector<std::vector<std::vector<WindowRecognition>>> view_windows;
  // Per location, how alike this method's views are to the actual views at the same
  // viewpoints (mean over the views, fraction of windows): `recognised_agreement` compares
  // the recogniser's window classes, `label_agreement` the majority classes of the label
  // images (the generated labels warped from the keyframes against the renderer's); NaN
  // when a view has no label image.
  std::vector<double> recognised_agreement;
  std::vector<double> label_agreement;
  // The recogniser's accuracy on this method's views against their own label images
  // (windows with a 60 % majority; NaN without label images): separates "the view shows the
  // wrong thing" (label agreement) from "the recogniser misreads what the view shows".
  double recognizer_accuracy_on_views = 0;
};

// One row of the sensitivity table.
struct SensitivityRow {
  std::string variable;  // "window_px", "features", "encoding"
  std::string value;
  std::array<double, kViewMethodCount> recognition_rate{};
  std::array<double, kViewMethodCount> highest_score_rate{};
  double object_accuracy = 0;
};

// Everything the experiment produced: figures for the report and the trained parts a route
// package needs (recogniser, location models per method, views, locations, grid, camera).
struct ExperimentReport {
  bool complete = false;  // false when a stage failed; then `error` says which and why
  std::string error;
  ExperimentOptions options;
  Route route;
  std::vector<Location> locations;
  Camera camera;  // pinhole camera of views and test inputs
  WindowGrid grid;
  std::shared_ptr<ObjectRecognizer> recognizer;
  RecognitionEvaluation recognition;  // on the held-out condition
  std::array<MethodResult, kViewMethodCount> methods;
  // The evaluation inputs (inputs_per_location per location, in route order) and their
  // window recognitions.
  std::vector<cv::Mat> test_inputs;
  std::vector<std::vector<WindowRecognition>> test_windows;
  int scaling_source_location = 0;
  std::array<int, 3> picture_locations = {0, 0, 0};
  std::vector<SensitivityRow> sensitivity;
  std::vector<StageTiming> timings;
  double total_seconds = 0;
  // Folders the experiment wrote (dataset, map, views), empty when none.
  std::filesystem::path dataset_dir;
  std::filesystem::path map_dir;
  std::filesystem::path views_dir;
  std::filesystem::path route_file;
  // The recogniser on the evaluation inputs themselves (their renderer labels; never used
  // for training), when the inputs have labels.
  RecognitionEvaluation recognition_on_test_inputs;
  nlohmann::json extra = nlohmann::json::object();  // map quality, synthesis figures

  const MethodResult& Method(ViewMethod m) const { return methods[static_cast<int>(m)]; }
  // Every figure as JSON (docs/formats.md, "Experiment report").
  nlohmann::json ToJson() const;
  // The report as Markdown: Table I beside the paper's figures, per-location results,
  // recognition per class, sensitivity, timings.
  std::string ToMarkdown() const;
  // Table I as fixed-width text beside the paper's figures.
  std::string TableText() const;
};

// The paper's Table I figures (percent), for reference in reports.
struct PaperTable {
  static constexpr std::array<double, kViewMethodCount> kRecognitionRate = {100.0, 100.0, 71.3};
  static constexpr std::array<double, kViewMethodCount> kHighestScoreRate = {95.0, 88.3, 63.3};
};

// Runs the whole experiment from nothing, writing the intermediate folders (dataset/, map/,
// route, views/) under `work_dir`: simulate acquisition, build the map by visual odometry,
// place the test route's twelve locations, generate proposed and scaling views, render the
// actual views, train the recogniser and three sets of location SVMs, evaluate on the test
// traversal. Throws OptionsError, ComputationError (a stage failed), CancelledError.
ExperimentReport RunExperiment(const ExperimentOptions& options,
                               const std::filesystem::path& work_dir, const Progress& progress);

// Options of EvaluateRoute: the same learning and evaluation, on existing folders.
struct EvaluateRouteOptions {
  std::filesystem::path dataset_dir;  // acquisition dataset (labels/ train the recogniser
                                      // unless `recognizer_model` or a window-label file)
  std::filesystem::path map_dir;
  std::filesystem::path route_file;        // route JSON
  std::filesystem::path views_dir;         // views/<method>/<location id>/NN.png per method
  std::filesystem::path test_dir;          // test inputs: a dataset folder or images/<location id>/
  std::filesystem::path recognizer_model;  // optional: an existing object model
  std::filesystem::path window_labels;     // optional: window-label file of real images
  ExperimentOptions experiment;            // learning, filter and placement settings
};

// Evaluates view sequences from existing folders through the same code as RunExperiment.
// Throws InputError naming the file for missing or malformed input (a route with fewer than
// two locations, a location with no views, mismatched window grids), CancelledError.
ExperimentReport EvaluateRoute(const EvaluateRouteOptions& options, const Progress& progress);

}  // namespace viewseq
