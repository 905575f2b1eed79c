#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/experiment_data.h"
#include "engine/pipeline/view_discrimination.h"

namespace viewseq {
namespace {

std::string Fixed(double v, int digits = 1) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

struct TrainedRecognizer {
  std::shared_ptr<ObjectRecognizer> recognizer;
  RecognitionEvaluation evaluation;
  bool evaluated = false;
};

TrainedRecognizer TrainRecognizer(const ExperimentData& data, const WindowGrid& grid,
                                  const FeatureOptions& features, const ExperimentOptions& options,
                                  const Progress& progress) {
  WindowTrainingSet train;
  train.grid = grid;
  train.features = features;
  for (std::size_t i = 0; i < data.recognizer_train.size(); ++i) {
    const LabelledImage& li = data.recognizer_train[i];
    if (li.labels.empty()) continue;
    const std::size_t first = train.samples.size();
    AddLabelledImage(train, li.image, li.labels, "recogniser image " + std::to_string(i));
    for (int k = 0; k < options.recognizer_jitter_copies; ++k) {
      AddLabelledImage(
          train,
          JitterImage(li.image, options.recognizer_jitter, HashMix(options.seed, 1000 * i + k)),
          li.labels, "recogniser image " + std::to_string(i) + " jittered");
    }
    for (std::size_t k = first; k < train.samples.size(); ++k) train.samples[k].group = li.group;
  }
  TrainedRecognizer out;
  out.recognizer = std::make_shared<ObjectRecognizer>(
      ObjectRecognizer::Train(train, options.recognizer, progress));
  WindowTrainingSet test;
  test.grid = grid;
  test.features = features;
  for (std::size_t i = 0; i < data.recognizer_test.size(); ++i) {
    const LabelledImage& li = data.recognizer_test[i];
    if (li.labels.empty()) continue;
    AddLabelledImage(test, li.image, li.labels, "held-out image " + std::to_string(i));
  }
  if (!test.samples.empty()) {
    out.evaluation = EvaluateRecognizer(*out.recognizer, test);
    out.evaluated = true;
  }
  return out;
}

// Window recognitions of every view and test input, computed once per recogniser.
struct Recognitions {
  std::array<std::vector<std::vector<std::vector<WindowRecognition>>>, kViewMethodCount> views;
  std::vector<std::vector<WindowRecognition>> tests;
};

Recognitions RecognizeAll(const ExperimentData& data, const ObjectRecognizer& recognizer,
                          const Progress& progress) {
  Recognitions r;
  std::vector<std::pair<const cv::Mat*, std::vector<WindowRecognition>*>> jobs;
  for (int m = 0; m < kViewMethodCount; ++m) {
    r.views[m].resize(data.views[m].size());
    for (std::size_t l = 0; l < data.views[m].size(); ++l) {
      r.views[m][l].resize(data.views[m][l].size());
      for (std::size_t v = 0; v < data.views[m][l].size(); ++v) {
        jobs.push_back({&data.views[m][l][v].image, &r.views[m][l][v]});
      }
    }
  }
  r.tests.resize(data.test_inputs.size());
  for (std::size_t i = 0; i < data.test_inputs.size(); ++i) {
    jobs.push_back({&data.test_inputs[i], &r.tests[i]});
  }
  std::atomic<int> done{0};
  ParallelFor(jobs.size(), [&](std::size_t j) {
    *jobs[j].second = recognizer.RecognizeWindows(*jobs[j].first);
    if ((++done) % 16 == 0) progress.Update(double(done) / jobs.size(), "object recognition");
  });
  return r;
}

// The encoded recognitions of every location's training views under the method.
std::vector<std::vector<std::vector<double>>> EncodeTrainingViews(
    ViewMethod method, const Recognitions& rec, LocationEncoding encoding,
    const std::vector<Location>& locations, int n) {
  const int m = static_cast<int>(method);
  std::vector<std::vector<std::vector<double>>> encoded(n);
  for (int l = 0; l < n; ++l) {
    if (rec.views[m][l].empty()) {
      const std::string id =
          l < static_cast<int>(locations.size()) ? locations[l].id : std::to_string(l);
      throw InputError("location " + id + " has no training views for the " +
                       ViewMethodName(method) + " method");
    }
    for (const auto& windows : rec.views[m][l]) encoded[l].push_back(EncodeView(windows, encoding));
  }
  return encoded;
}

// Runs the Markov filter over the test inputs, keeping each step's belief and likelihoods;
// returns how many inputs the single most likely location got right.
int FilterTestInputs(const ExperimentData& data, const Recognitions& rec, LocationEncoding encoding,
                     const ExperimentOptions& options, int n, MethodResult& result) {
  MarkovFilter filter(n, options.filter);
  int single_correct = 0;
  for (std::size_t i = 0; i < rec.tests.size(); ++i) {
    const std::vector<double> likelihood =
        result.models->Likelihoods(EncodeView(rec.tests[i], encoding));
    filter.Step(likelihood);
    result.beliefs.push_back(filter.belief());
    result.likelihoods.push_back(likelihood);
    const int best = static_cast<int>(std::max_element(likelihood.begin(), likelihood.end()) -
                                      likelihood.begin());
    single_correct += best == data.test_true_location[i];
  }
  return single_correct;
}

// The recogniser's accuracy on the method's own views, against their majority window labels
// (NaN without labelled views).
double RecognizerAccuracyOnViews(const ExperimentData& data, const Recognitions& rec,
                                 const WindowGrid& grid, int m, int n) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int own_total = 0, own_correct = 0;
  for (int l = 0; l < n; ++l) {
    for (std::size_t v = 0; v < data.views[m][l].size() && v < rec.views[m][l].size(); ++v) {
      const cv::Mat& labels = data.views[m][l][v].labels;
      if (labels.empty() || labels.size() != data.views[m][l][v].image.size()) continue;
      const auto truth = MajorityWindowLabels(labels, grid);
      for (std::size_t w = 0; w < truth.size() && w < rec.views[m][l][v].size(); ++w) {
        if (truth[w] == ObjectClass::kVoid) continue;
        ++own_total;
        own_correct += truth[w] == rec.views[m][l][v][w].label;
      }
    }
  }
  return own_total > 0 ? static_cast<double>(own_correct) / own_total : nan;
}

// Per location, how far the method's views agree with the actual ones: in recognised window
// labels and in true (majority) window labels.
void AddAgreementWithActual(const ExperimentData& data, const Recognitions& rec,
                            const WindowGrid& grid, int m, int n, MethodResult& result) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int l = 0; l < n; ++l) {
    double recognised = 0, labelled = 0;
    int views = 0, labelled_views = 0;
    const std::size_t count = std::min(rec.views[m][l].size(), rec.views[0][l].size());
    for (std::size_t v = 0; v < count; ++v) {
      const auto& a = rec.views[0][l][v];
      const auto& b = rec.views[m][l][v];
      int same = 0;
      for (std::size_t w = 0; w < a.size() && w < b.size(); ++w) same += a[w].label == b[w].label;
      recognised += a.empty() ? 0.0 : static_cast<double>(same) / a.size();
      ++views;
      const cv::Mat& la = data.views[0][l][v].labels;
      const cv::Mat& lb = data.views[m][l][v].labels;
      if (la.empty() || lb.empty() || la.size() != lb.size()) continue;
      const auto wa = MajorityWindowLabels(la, grid);
      const auto wb = MajorityWindowLabels(lb, grid);
      int both = 0, equal = 0;
      for (std::size_t w = 0; w < wa.size() && w < wb.size(); ++w) {
        if (wa[w] == ObjectClass::kVoid) continue;
        ++both;
        equal += wa[w] == wb[w];
      }
      if (both == 0) continue;
      labelled += static_cast<double>(equal) / both;
      ++labelled_views;
    }
    result.recognised_agreement.push_back(views > 0 ? recognised / views : nan);
    result.label_agreement.push_back(labelled_views > 0 ? labelled / labelled_views : nan);
  }
}

MethodResult EvaluateMethod(ViewMethod method, const ExperimentData& data, const Recognitions& rec,
                            const WindowGrid& grid, LocationEncoding encoding,
                            const ExperimentOptions& options,
                            const std::vector<Location>& locations, const Progress& progress) {
  const int m = static_cast<int>(method);
  const int n = static_cast<int>(rec.views[m].size());
  if (n < 2) {
    throw InputError("the route has " + std::to_string(n) +
                     " locations; localization needs at least two");
  }
  MethodResult result;
  result.method = method;
  std::vector<std::vector<std::vector<double>>> encoded =
      EncodeTrainingViews(method, rec, encoding, locations, n);
  LocationModelsOptions lo = options.location;
  lo.encoding = encoding;
  lo.svm.seed = options.seed + 17 * m;
  result.models =
      std::make_shared<LocationModels>(LocationModels::Train(encoded, grid, lo, progress));
  const int single_correct = FilterTestInputs(data, rec, encoding, options, n, result);
  result.true_location = data.test_true_location;
  result.metrics = ComputeLocalizationMetrics(result.beliefs, result.true_location, n,
                                              options.filter.nonzero_epsilon);
  result.single_view_accuracy =
      rec.tests.empty() ? 0 : 100.0 * single_correct / static_cast<double>(rec.tests.size());
  result.views.resize(n);
  for (int l = 0; l < n; ++l) {
    for (const LabelledImage& li : data.views[m][l]) result.views[l].push_back(li.image);
  }
  result.view_windows = rec.views[m];
  result.recognizer_accuracy_on_views = RecognizerAccuracyOnViews(data, rec, grid, m, n);
  AddAgreementWithActual(data, rec, grid, m, n, result);
  return result;
}

// Draws of the location SVMs' probability folds in the experiment's report, and the step
// between their seeds (above any location count).
constexpr int kFoldDraws = 5;
constexpr unsigned long long kFoldDrawSeedStep = 100003;

// `main`'s highest-score rate, then the rates of kFoldDraws - 1 more trainings of the
// method's location SVMs that differ from it only in the seed of libsvm's folds.
std::vector<double> HighestScoreRateOverFoldDraws(ViewMethod method, const ExperimentData& data,
                                                  const Recognitions& rec, const WindowGrid& grid,
                                                  LocationEncoding encoding,
                                                  const ExperimentOptions& options,
                                                  const std::vector<Location>& locations,
                                                  const MethodResult& main) {
  const int m = static_cast<int>(method);
  const int n = static_cast<int>(rec.views[m].size());
  const std::vector<std::vector<std::vector<double>>> encoded =
      EncodeTrainingViews(method, rec, encoding, locations, n);
  std::vector<double> rates = {main.metrics.highest_score_rate};
  for (int draw = 1; draw < kFoldDraws; ++draw) {
    LocationModelsOptions lo = options.location;
    lo.encoding = encoding;
    lo.svm.seed = options.seed + 17 * m + kFoldDrawSeedStep * draw;
    MethodResult other;
    other.models =
        std::make_shared<LocationModels>(LocationModels::Train(encoded, grid, lo, Progress()));
    FilterTestInputs(data, rec, encoding, options, n, other);
    rates.push_back(ComputeLocalizationMetrics(other.beliefs, data.test_true_location, n,
                                               options.filter.nonzero_epsilon)
                        .highest_score_rate);
  }
  return rates;
}

void CheckGrids(const ExperimentData& data, const WindowGrid& grid) {
  auto check = [&](const cv::Mat& image, const std::string& what) {
    if (!grid.Fits(image.size())) {
      throw InputError(what + " is " + std::to_string(image.cols) + "x" +
                       std::to_string(image.rows) + " but the window grid is " + grid.ToString());
    }
  };
  for (int m = 0; m < kViewMethodCount; ++m) {
    for (std::size_t l = 0; l < data.views[m].size(); ++l) {
      for (std::size_t v = 0; v < data.views[m][l].size(); ++v) {
        check(data.views[m][l][v].image, std::string(ViewMethodName(static_cast<ViewMethod>(m))) +
                                             " view " + std::to_string(v) + " of location " +
                                             std::to_string(l));
      }
    }
  }
  for (std::size_t i = 0; i < data.test_inputs.size(); ++i) {
    check(data.test_inputs[i], "test input " + std::to_string(i));
  }
}

// The given recogniser, or one trained on the recogniser images (with report.grid, set here).
TrainedRecognizer GivenOrTrainedRecognizer(const ExperimentData& data,
                                           const ExperimentOptions& options,
                                           const Progress& progress, ExperimentReport& report) {
  TrainedRecognizer trained;
  if (data.given_recognizer) {
    trained.recognizer = data.given_recognizer;
    report.grid = trained.recognizer->grid();
  } else {
    report.grid = WindowGrid(data.camera.width(), data.camera.height(), options.window_px);
    trained = TrainRecognizer(data, report.grid, options.features, options, progress.Sub(0, 0.4));
  }
  return trained;
}

// The recogniser's figures on the labelled test inputs (when there are any).
void EvaluateOnTestInputs(const ExperimentData& data, ExperimentReport& report) {
  WindowTrainingSet inputs;
  inputs.grid = report.grid;
  inputs.features = report.recognizer->features();
  for (std::size_t i = 0; i < data.test_inputs.size(); ++i) {
    if (data.test_labels[i].empty()) continue;
    AddLabelledImage(inputs, data.test_inputs[i], data.test_labels[i],
                     "test input " + std::to_string(i));
  }
  if (!inputs.samples.empty()) {
    report.recognition_on_test_inputs = EvaluateRecognizer(*report.recognizer, inputs);
  }
}

void ChoosePictureLocations(const ExperimentData& data, const ExperimentOptions& options,
                            ExperimentReport& report) {
  // Pictures: locations like the paper's A (near the acquisition road), B and C (far).
  const int n = static_cast<int>(data.views[0].size());
  if (data.distance_to_acquisition_m.size() == static_cast<std::size_t>(n) && n >= 3) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return data.distance_to_acquisition_m[a] < data.distance_to_acquisition_m[b];
    });
    report.picture_locations = {order.front(), order[n / 2], order.back()};
  } else {
    report.picture_locations = {0, n / 2, std::max(0, n - 1)};
  }
  for (int i = 0; i < 3; ++i) {
    if (options.picture_locations[i] >= 0 && options.picture_locations[i] < n) {
      report.picture_locations[i] = options.picture_locations[i];
    }
  }
  report.scaling_source_location = report.picture_locations[0];
}

// One row of the sensitivity table: the whole evaluation again with one setting changed
// (reusing the main recogniser and its recognitions when the window and features are the same).
void AddSensitivityRow(const ExperimentData& data, const ExperimentOptions& options,
                       const Recognitions& rec, const Progress& progress,
                       const std::string& variable, const std::string& value, int window_px,
                       const FeatureOptions& features, LocationEncoding encoding,
                       ExperimentReport& report) {
  SensitivityRow row;
  row.variable = variable;
  row.value = value;
  const WindowGrid grid(data.camera.width(), data.camera.height(), window_px);
  TrainedRecognizer t;
  const bool same = window_px == options.window_px && features == options.features;
  if (same) {
    t.recognizer = report.recognizer;
    t.evaluation = report.recognition;
  } else {
    t = TrainRecognizer(data, grid, features, options, Progress(nullptr, progress.token()));
  }
  const Recognitions r =
      same ? rec : RecognizeAll(data, *t.recognizer, Progress(nullptr, progress.token()));
  row.object_accuracy = 100.0 * t.evaluation.accuracy;
  for (int m = 0; m < kViewMethodCount; ++m) {
    if (!data.has_method[m]) continue;
    const MethodResult mr =
        EvaluateMethod(static_cast<ViewMethod>(m), data, r, grid, encoding, options,
                       report.locations, Progress(nullptr, progress.token()));
    row.recognition_rate[m] = mr.metrics.recognition_rate;
    row.highest_score_rate[m] = mr.metrics.highest_score_rate;
  }
  report.sensitivity.push_back(row);
  LogInfo("sensitivity: " + variable + " = " + value + " done");
}

// The sensitivity table: window sizes, feature sets and location encodings.
void RunSensitivity(const ExperimentData& data, const ExperimentOptions& options,
                    const Recognitions& rec, const Progress& progress, ExperimentReport& report) {
  auto run_row = [&](const std::string& variable, const std::string& value, int window_px,
                     const FeatureOptions& features, LocationEncoding encoding) {
    AddSensitivityRow(data, options, rec, progress, variable, value, window_px, features, encoding,
                      report);
  };
  const int w = options.window_px;
  for (int px : {w / 2, w, 2 * w}) {
    if (px < 4 || px > std::min(data.camera.width(), data.camera.height())) continue;
    run_row("window_px", std::to_string(px), px, options.features, options.location.encoding);
  }
  run_row("features", "paper (r, g, b, edge)", w, FeatureOptions::PaperOnly(),
          options.location.encoding);
  run_row("features", "all", w, FeatureOptions(), options.location.encoding);
  for (LocationEncoding e : {LocationEncoding::kOneHot, LocationEncoding::kProbabilities}) {
    run_row("encoding", LocationEncodingName(e), w, options.features, e);
  }
}

}  // namespace

void RunLearningAndEvaluation(const ExperimentData& data, const ExperimentOptions& options,
                              ExperimentReport& report, const Progress& progress,
                              const std::function<void(const std::string&)>& stage_done) {
  if (data.test_inputs.size() != data.test_true_location.size() || data.test_inputs.empty()) {
    throw InputError("the evaluation needs test inputs with their true locations");
  }
  report.camera = data.camera;
  const TrainedRecognizer trained = GivenOrTrainedRecognizer(data, options, progress, report);
  CheckGrids(data, report.grid);
  report.recognizer = trained.recognizer;
  if (trained.evaluated) report.recognition = trained.evaluation;
  report.extra["recognition_evaluated"] = trained.evaluated;
  stage_done("object recogniser");

  const Recognitions rec = RecognizeAll(data, *report.recognizer, progress.Sub(0.4, 0.6));
  if (data.test_labels.size() == data.test_inputs.size()) EvaluateOnTestInputs(data, report);
  report.test_inputs = data.test_inputs;
  report.test_windows = rec.tests;
  stage_done("object recognition");

  for (int m = 0; m < kViewMethodCount; ++m) {
    if (!data.has_method[m]) continue;
    report.methods[m] = EvaluateMethod(static_cast<ViewMethod>(m), data, rec, report.grid,
                                       options.location.encoding, options, report.locations,
                                       progress.Sub(0.6 + 0.1 * m, 0.7 + 0.1 * m));
    report.methods[m].highest_score_rate_over_fold_draws = HighestScoreRateOverFoldDraws(
        static_cast<ViewMethod>(m), data, rec, report.grid, options.location.encoding, options,
        report.locations, report.methods[m]);
  }
  stage_done("location SVMs and Markov filter");

  ChoosePictureLocations(data, options, report);

  if (options.sensitivity && !data.given_recognizer) {
    RunSensitivity(data, options, rec, progress, report);
    stage_done("sensitivity");
  }
}

namespace {

nlohmann::json FiniteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json FiniteOrNull(const std::vector<double>& values) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : values) a.push_back(FiniteOrNull(x));
  return a;
}

// The views' discrimination of one method; none when the method has no evaluated inputs
// (a method left out, or a report of a run that failed before the evaluation).
std::optional<ViewDiscrimination> DiscriminationOf(
    const MethodResult& r, const std::vector<std::vector<WindowRecognition>>& tests) {
  if (tests.empty() || r.true_location.size() != tests.size()) return std::nullopt;
  return MeasureViewDiscrimination(tests, r.true_location, r.view_windows);
}

// "mean (min-max)" of a method's highest-score rates over the fold draws, or "n/a".
std::string FoldDrawsCell(const MethodResult& r) {
  const std::vector<double>& rates = r.highest_score_rate_over_fold_draws;
  if (rates.empty()) return "n/a";
  double sum = 0;
  for (double rate : rates) sum += rate;
  const auto [lo, hi] = std::minmax_element(rates.begin(), rates.end());
  return Fixed(sum / static_cast<double>(rates.size())) + " (" + Fixed(*lo) + "-" + Fixed(*hi) +
         ")";
}

// One method's row of Table I with its per-location figures, agreements, beliefs and the
// selected parameters of its location SVMs.
nlohmann::json MethodResultToJson(const MethodResult& r, int method,
                                  const std::vector<Location>& locations,
                                  const std::vector<std::vector<WindowRecognition>>& tests) {
  nlohmann::json mj = r.metrics.ToJson();
  for (std::size_t k = 0; k < mj["per_location"].size() && k < locations.size(); ++k) {
    mj["per_location"][k]["id"] = locations[k].id;
  }
  mj["single_view_accuracy"] = r.single_view_accuracy;
  mj["highest_score_rate_over_fold_draws"] = r.highest_score_rate_over_fold_draws;
  const std::optional<ViewDiscrimination> discrimination = DiscriminationOf(r, tests);
  mj["view_discrimination"] = discrimination ? discrimination->ToJson() : nlohmann::json();
  mj["recognizer_accuracy_on_views"] = FiniteOrNull(r.recognizer_accuracy_on_views);
  mj["recognised_agreement_with_actual"] = FiniteOrNull(r.recognised_agreement);
  mj["label_agreement_with_actual"] = FiniteOrNull(r.label_agreement);
  mj["paper_recognition_rate"] = PaperTable::kRecognitionRate[method];
  mj["paper_highest_score_rate"] = PaperTable::kHighestScoreRate[method];
  mj["beliefs"] = r.beliefs;
  mj["true_location"] = r.true_location;
  if (r.models) {
    mj["location_models"] = r.models->MetadataJson();
    nlohmann::json sel = nlohmann::json::array();
    for (int l = 0; l < r.models->LocationCount(); ++l) {
      sel.push_back(
          {{"c", r.models->svm(l).selection().c}, {"gamma", r.models->svm(l).selection().gamma}});
    }
    mj["location_svms"] = sel;
  }
  return mj;
}

// The recogniser's window classes of every view and test input, one string per image with
// one ObjectClass id digit per window in window order (for comparing views by hand).
nlohmann::json WindowClassesToJson(const ExperimentReport& report) {
  auto class_string = [](const std::vector<WindowRecognition>& windows) {
    std::string s;
    for (const WindowRecognition& w : windows) s.push_back(static_cast<char>('0' + int(w.label)));
    return s;
  };
  nlohmann::json windows = nlohmann::json::object();
  nlohmann::json tests = nlohmann::json::array();
  for (const auto& t : report.test_windows) tests.push_back(class_string(t));
  windows["test"] = tests;
  for (int m = 0; m < kViewMethodCount; ++m) {
    nlohmann::json per_location = nlohmann::json::array();
    for (const auto& location : report.methods[m].view_windows) {
      nlohmann::json views = nlohmann::json::array();
      for (const auto& v : location) views.push_back(class_string(v));
      per_location.push_back(views);
    }
    windows[ViewMethodName(static_cast<ViewMethod>(m))] = per_location;
  }
  return windows;
}

}  // namespace

nlohmann::json ExperimentReport::ToJson() const {
  nlohmann::json j;
  j["format"] = "viewseq-experiment-report";
  j["version"] = 1;
  j["complete"] = complete;
  j["error"] = error;
  j["seed"] = options.seed;
  j["options"] = options.ToJson();
  j["route"] = RouteToJson(route);
  j["camera"] = camera.ToString();
  j["grid"] = grid.ToJson();
  nlohmann::json locs = nlohmann::json::array();
  for (const Location& l : locations) {
    locs.push_back({{"id", l.id},
                    {"position", {l.position.x(), l.position.y()}},
                    {"heading_deg", RadToDeg(l.heading_rad)}});
  }
  j["locations"] = locs;
  j["inputs_per_location"] = options.inputs_per_location;
  j["recognition"] = recognition.ToJson();
  j["recognition_on_test_inputs"] = recognition_on_test_inputs.ToJson();
  nlohmann::json table = nlohmann::json::object();
  for (int m = 0; m < kViewMethodCount; ++m) {
    table[ViewMethodName(static_cast<ViewMethod>(m))] =
        MethodResultToJson(methods[m], m, locations, test_windows);
  }
  j["methods"] = table;
  j["window_classes"] = WindowClassesToJson(*this);
  if (recognizer) j["object_model"] = recognizer->MetadataJson();
  j["picture_locations"] = picture_locations;
  nlohmann::json sens = nlohmann::json::array();
  for (const SensitivityRow& row : sensitivity) {
    sens.push_back({{"variable", row.variable},
                    {"value", row.value},
                    {"object_accuracy", row.object_accuracy},
                    {"recognition_rate", row.recognition_rate},
                    {"highest_score_rate", row.highest_score_rate}});
  }
  j["sensitivity"] = sens;
  nlohmann::json times = nlohmann::json::array();
  for (const StageTiming& t : timings)
    times.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
  j["timings"] = times;
  j["total_seconds"] = total_seconds;
  j["folders"] = {{"dataset", dataset_dir.string()},
                  {"map", map_dir.string()},
                  {"views", views_dir.string()},
                  {"route", route_file.string()}};
  j["extra"] = extra;
  return j;
}

std::string ExperimentReport::TableText() const {
  std::ostringstream out;
  out << "TABLE I  Comparison of view sequences in terms of localization accuracy (%)\n";
  out << "                      actual    proposed  scaling   | paper: actual proposed scaling\n";
  auto row = [&](const char* name, bool highest) {
    char line[200];
    const auto& paper = highest ? PaperTable::kHighestScoreRate : PaperTable::kRecognitionRate;
    auto v = [&](int m) {
      return highest ? methods[m].metrics.highest_score_rate : methods[m].metrics.recognition_rate;
    };
    std::snprintf(line, sizeof(line),
                  "%-20s  %-8.1f  %-8.1f  %-8.1f  |        %-6.1f %-8.1f %-6.1f\n", name, v(0),
                  v(1), v(2), paper[0], paper[1], paper[2]);
    out << line;
  };
  row("Recognition rate", false);
  row("Highest-score rate", true);
  out << "(" << methods[0].metrics.inputs << " inputs: " << locations.size() << " locations x "
      << options.inputs_per_location << ")\n";
  return out.str();
}

namespace {

void AppendConfusion(std::ostringstream& md, const RecognitionEvaluation& evaluation) {
  for (int t = 0; t < kObjectClassCount; ++t) {
    md << "    " << ObjectClassName(kObjectClasses[t]) << ":";
    for (int p = 0; p < kObjectClassCount; ++p) md << " " << evaluation.confusion[t][p];
    md << "\n";
  }
}

// Recognized / highest per location and method, then the agreements with the actual views.
void AppendPerLocationTable(std::ostringstream& md, const ExperimentReport& r) {
  md << "## Per location\n\nRecognized / highest of " << r.options.inputs_per_location
     << " inputs per method; then the agreement of the proposed and scaled views with the "
        "actual views at the same viewpoints (% of windows): recogniser classes, and label "
        "images (generated labels warped from the keyframes vs the renderer's).\n\n"
        "| location | actual | proposed | scaling | proposed rec. agr. | scaling rec. agr. | "
        "proposed label agr. | scaling label agr. |\n|---|---|---|---|---|---|---|---|\n";
  auto agreement = [](const std::vector<double>& v, std::size_t l) {
    return l < v.size() ? Fixed(100 * v[l]) : std::string("-");
  };
  for (std::size_t l = 0; l < r.locations.size(); ++l) {
    md << "| " << r.locations[l].id;
    for (int m = 0; m < 3; ++m) {
      const auto& per = r.methods[m].metrics.per_location;
      if (l < per.size())
        md << " | " << per[l].recognized << " / " << per[l].highest;
      else
        md << " | -";
    }
    for (int m = 1; m < 3; ++m) md << " | " << agreement(r.methods[m].recognised_agreement, l);
    for (int m = 1; m < 3; ++m) md << " | " << agreement(r.methods[m].label_agreement, l);
    md << " |\n";
  }
}

// The object recogniser on the held-out condition and on the evaluation inputs.
void AppendRecognitionSection(std::ostringstream& md, const ExperimentReport& r) {
  const RecognitionEvaluation& held_out = r.recognition;
  const RecognitionEvaluation& ti = r.recognition_on_test_inputs;
  md << "\n## Object recognition on the held-out condition (" << r.options.recognizer_test_condition
     << ", images taken like the training images)\n\nAccuracy " << Fixed(100 * held_out.accuracy)
     << " % over " << held_out.total << " windows; on the evaluation inputs themselves (test "
     << "route, their renderer labels) " << Fixed(100 * ti.accuracy) << " % over " << ti.total
     << " windows.\n\n| class | precision | recall | windows | inputs: precision | inputs: "
        "recall | inputs: windows |\n|---|---|---|---|---|---|---|\n";
  for (int c = 0; c < kObjectClassCount; ++c) {
    md << "| " << ObjectClassName(kObjectClasses[c]) << " | " << Fixed(100 * held_out.precision[c])
       << " | " << Fixed(100 * held_out.recall[c]) << " | " << held_out.support[c] << " | "
       << Fixed(100 * ti.precision[c]) << " | " << Fixed(100 * ti.recall[c]) << " | "
       << ti.support[c] << " |\n";
  }
  md << "\nConfusion matrix (rows true, columns predicted: sky tree building uniform other)\n\n";
  AppendConfusion(md, held_out);
  if (ti.total > 0) {
    md << "\nOn the evaluation inputs:\n\n";
    AppendConfusion(md, ti);
  }
}

}  // namespace

std::string ExperimentReport::ToMarkdown() const {
  std::ostringstream md;
  md << "# View-sequence localization experiment\n\n";
  if (!complete) md << "**Incomplete: " << error << "**\n\n";
  md << "Seed " << options.seed << (options.quick ? ", quick preset" : ", full preset")
     << "; views " << camera.width() << "x" << camera.height() << ", window grid "
     << grid.ToString() << "; " << locations.size() << " locations x "
     << options.inputs_per_location << " test inputs (condition " << options.test_condition
     << ", lateral offset " << Fixed(options.test_lateral_offset_m, 2) << " m, heading jitter "
     << Fixed(options.test_heading_jitter_deg, 1) << " deg).\n\n";
  md << "## Table I\n\n| | actual | proposed | scaling | paper actual | paper proposed | paper "
        "scaling |\n|---|---|---|---|---|---|---|\n";
  md << "| Recognition rate";
  for (int m = 0; m < 3; ++m) md << " | " << Fixed(methods[m].metrics.recognition_rate);
  for (int m = 0; m < 3; ++m) md << " | " << Fixed(PaperTable::kRecognitionRate[m]);
  md << " |\n| Highest-score rate";
  for (int m = 0; m < 3; ++m) md << " | " << Fixed(methods[m].metrics.highest_score_rate);
  for (int m = 0; m < 3; ++m) md << " | " << Fixed(PaperTable::kHighestScoreRate[m]);
  md << " |\n| Highest-score rate, mean of " << kFoldDraws
     << " draws of the SVMs' probability folds (min-max)";
  for (int m = 0; m < 3; ++m) md << " | " << FoldDrawsCell(methods[m]);
  md << " | | | |\n| Single view, no filter (argmax)";
  for (int m = 0; m < 3; ++m) md << " | " << Fixed(methods[m].single_view_accuracy);
  md << " | | | |\n| Nearest view by window classes, no SVM";
  for (int m = 0; m < 3; ++m) {
    const std::optional<ViewDiscrimination> discrimination =
        DiscriminationOf(methods[m], test_windows);
    md << " | " << (discrimination ? Fixed(discrimination->nearest_view_accuracy) : "n/a");
  }
  md << " | | | |\n| Recogniser accuracy on the views (vs their label images)";
  for (int m = 0; m < 3; ++m) md << " | " << Fixed(100 * methods[m].recognizer_accuracy_on_views);
  md << " | | | |\n\n";
  AppendPerLocationTable(md, *this);
  AppendRecognitionSection(md, *this);
  if (!sensitivity.empty()) {
    md << "\n## Sensitivity (recognition / highest-score rate, %)\n\n| variable | value | "
          "object acc. | actual | proposed | scaling |\n|---|---|---|---|---|---|\n";
    for (const SensitivityRow& r : sensitivity) {
      md << "| " << r.variable << " | " << r.value << " | " << Fixed(r.object_accuracy);
      for (int m = 0; m < 3; ++m) {
        md << " | " << Fixed(r.recognition_rate[m]) << " / " << Fixed(r.highest_score_rate[m]);
      }
      md << " |\n";
    }
  }
  md << "\n## Stage timings\n\n| stage | seconds |\n|---|---|\n";
  for (const StageTiming& t : timings)
    md << "| " << t.stage << " | " << Fixed(t.seconds, 2) << " |\n";
  md << "| total | " << Fixed(total_seconds, 2) << " |\n";
  return md.str();
}

}  // namespace viewseq
