#include "engine/pipeline/experiment.h"

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/pipeline/experiment_outputs.h"
#include "engine/route/route.h"

namespace viewseq {
namespace {

// Condition names are world presets, checked before anything runs; the recogniser may not be
// trained on the evaluation or the held-out condition.
TEST(Experiment, OptionsRefuseUnknownAndLeakingConditions) {
  ExperimentOptions o = ExperimentOptions::Quick();
  EXPECT_NO_THROW(o.Check());
  for (const std::string& c : o.recognizer_conditions) {
    EXPECT_NE(c, o.test_condition);
    EXPECT_NE(c, o.recognizer_test_condition);
  }
  o.recognizer_conditions = {"acquisition", "overcast"};
  EXPECT_THROW(o.Check(), OptionsError);
  o = ExperimentOptions::Quick();
  o.recognizer_conditions = {"acquisition", "test-a"};  // the evaluation condition
  EXPECT_THROW(o.Check(), OptionsError);
  o = ExperimentOptions::Quick();
  o.recognizer_test_condition = "acquisition";  // also a training condition
  EXPECT_THROW(o.Check(), OptionsError);
  o = ExperimentOptions::Quick();
  o.test_condition = "evening";
  EXPECT_THROW(o.Check(), OptionsError);
  o = ExperimentOptions::Quick();
  o.recognizer_test_condition = "overcast";
  EXPECT_THROW(o.Check(), OptionsError);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("viewseq_experiment_options_" + std::to_string(::getpid()));
  EXPECT_THROW(RunExperiment(o, dir, Progress()), OptionsError);
  EXPECT_FALSE(std::filesystem::exists(dir / "dataset"));
  std::filesystem::remove_all(dir);
}

// The quick experiment end to end, then the same learning from the folders it wrote.
TEST(Experiment, QuickRunIsCompleteAndSelfConsistent) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("viewseq_experiment_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const ExperimentOptions options = ExperimentOptions::Quick();
  const ExperimentReport report = RunExperiment(options, dir, Progress());
  ASSERT_TRUE(report.complete);
  std::printf("%s", report.TableText().c_str());
  const int n = static_cast<int>(report.locations.size());
  EXPECT_EQ(n, 12);
  for (int m = 0; m < kViewMethodCount; ++m) {
    const LocalizationMetrics& metrics = report.methods[m].metrics;
    EXPECT_EQ(metrics.inputs, n * options.inputs_per_location);
    EXPECT_GE(metrics.recognition_rate, 0.0);
    EXPECT_LE(metrics.recognition_rate, 100.0);
    EXPECT_GE(metrics.highest_score_rate, 0.0);
    EXPECT_LE(metrics.highest_score_rate, metrics.recognition_rate + 1e-9);
    int inputs = 0, recognized = 0;
    for (const LocationResult& r : metrics.per_location) {
      EXPECT_EQ(r.inputs, options.inputs_per_location);
      inputs += r.inputs;
      recognized += r.recognized;
    }
    EXPECT_EQ(inputs, metrics.inputs);
    EXPECT_NEAR(100.0 * recognized / inputs, metrics.recognition_rate, 1e-9);
    ASSERT_TRUE(report.methods[m].models);
    EXPECT_EQ(report.methods[m].models->LocationCount(), n);
  }
  const auto& actual = report.Method(ViewMethod::kActual).metrics;
  const auto& scaling = report.Method(ViewMethod::kScaling).metrics;
  EXPECT_GE(actual.recognition_rate, scaling.recognition_rate);
  EXPECT_GE(actual.highest_score_rate, scaling.highest_score_rate);
  EXPECT_GE(actual.recognition_rate, 80.0);
  // With jittered training copies the recogniser reads test-a's light (an overcast sky that
  // neither training condition has) and the actual views localise with the filter.
  EXPECT_GE(actual.highest_score_rate, 80.0);
  EXPECT_GT(report.recognition.total, 100);
  EXPECT_GE(report.recognition.accuracy, 0.85);
  for (int c = 0; c < kObjectClassCount; ++c) {
    if (report.recognition.support[c] < 20) continue;
    EXPECT_GE(report.recognition.recall[c], 0.7) << ObjectClassName(kObjectClasses[c]);
  }
  // Agreement with the actual views: one figure per location, the actual views agree with
  // themselves, generated views are somewhere in [0, 1].
  for (int m = 0; m < kViewMethodCount; ++m) {
    const MethodResult& r = report.methods[m];
    ASSERT_EQ(r.recognised_agreement.size(), static_cast<std::size_t>(n));
    ASSERT_EQ(r.label_agreement.size(), static_cast<std::size_t>(n));
    for (int l = 0; l < n; ++l) {
      if (m == 0) {
        EXPECT_DOUBLE_EQ(r.recognised_agreement[l], 1.0);
        EXPECT_DOUBLE_EQ(r.label_agreement[l], 1.0);
      }
      EXPECT_GE(r.recognised_agreement[l], 0.0);
      EXPECT_LE(r.recognised_agreement[l], 1.0);
    }
    EXPECT_GT(r.recognizer_accuracy_on_views, 0.5);
  }
  // The synthesis diagnosis covers every window of every proposed view once.
  const nlohmann::json& diagnosis = report.extra.at("synthesis_diagnosis");
  int windows = 0;
  for (const char* k : {"points_above_horizon", "points_below_horizon", "empty_above_horizon",
                        "empty_below_horizon"}) {
    windows += diagnosis.at(k).at("windows").get<int>();
  }
  EXPECT_EQ(windows, n * options.placement.training_views * report.grid.count());

  WriteExperimentOutputs(report, dir);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "views_abc.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "belief_proposed.png"));

  // `viewseq evaluate` on the written folders reproduces the actual column.
  EvaluateRouteOptions eval;
  eval.experiment = options;
  eval.route_file = report.route_file;
  eval.views_dir = dir / "views";
  eval.test_dir = dir / "test";
  eval.recognizer_model = dir / "models" / "objects.svm";
  const ExperimentReport again = EvaluateRoute(eval, Progress());
  ASSERT_TRUE(again.complete);
  EXPECT_EQ(again.Method(ViewMethod::kActual).metrics.inputs, actual.inputs);
  EXPECT_NEAR(again.Method(ViewMethod::kActual).metrics.recognition_rate, actual.recognition_rate,
              100.0 / actual.inputs + 1e-9);

  // Bad input: a location without views, a route with fewer than two locations, an object
  // model whose grid does not match the images.
  std::filesystem::remove_all(dir / "views" / "scaling" / report.locations[3].id);
  std::filesystem::create_directories(dir / "views" / "scaling" / report.locations[3].id);
  EXPECT_THROW(EvaluateRoute(eval, Progress()), InputError);
  std::filesystem::remove_all(dir / "views" / "scaling");
  Route tiny;
  tiny.name = "tiny";
  tiny.vertices = {{5, 5}, {5, 5}};  // one distinct vertex: no route
  WriteRoute(dir / "tiny.json", tiny);
  EvaluateRouteOptions bad = eval;
  bad.route_file = dir / "tiny.json";
  EXPECT_THROW(EvaluateRoute(bad, Progress()), InputError);
  bad = eval;
  bad.experiment.window_px = options.window_px * 2;
  bad.recognizer_model.clear();
  bad.window_labels.clear();
  EXPECT_THROW(EvaluateRoute(bad, Progress()), InputError);  // no labels beside the views
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace viewseq
