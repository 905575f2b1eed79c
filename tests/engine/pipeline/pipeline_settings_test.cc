// The settings tree: its defaults are the experiment's, its JSON form reads back to the same
// tree, and a file with an unknown field, a value of the wrong type or out of range is refused
// naming the file and the field.
#include "engine/pipeline/pipeline_settings.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/pipeline/build_map.h"

namespace viewseq {
namespace {

// The InputError of reading `json` as the tree of file "s.json".
InputError RefusalOf(const nlohmann::json& json) {
  try {
    PipelineSettingsFromJson(json, "s.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << json.dump();
  return InputError("", 0, "", "");
}

TEST(PipelineSettings, DefaultsAreTheExperimentsAndTheQuickPresetItsQuickOne) {
  // ExperimentSettings repeats ExperimentOptions' own fields; a default changed in one place
  // only would make `viewseq demo` and the tree disagree.
  EXPECT_EQ(PipelineSettingsToJson(PipelineSettings()),
            PipelineSettingsToJson(SettingsOfExperiment(ExperimentOptions())));
  EXPECT_EQ(ExperimentOptionsFor(PipelineSettings()).ToJson(), ExperimentOptions().ToJson());
  EXPECT_EQ(ExperimentOptionsFor(PipelineSettings::Quick()).ToJson(),
            ExperimentOptions::Quick().ToJson());
  EXPECT_EQ(PipelineSettings::Quick().views.window_px, 10);
}

TEST(PipelineSettings, JsonReadsBackToTheSameTree) {
  PipelineSettings s;
  s.views.width = 400;
  s.synthesis_method = SynthesisMethod::kPaper;
  s.synthesis.window_depth = WindowDepth::kMean;
  s.synthesis.sky_visibility_candidates = 32;
  s.scaling.nominal_depth_m = 15;
  s.mapping.tracker.lk_window_px = 11;
  s.mapping.relative_pose.solver = RelativePoseSolver::kFivePoint;
  s.mapping.flow.long_baseline_m = 3;
  s.posed_mapping.pair_window = 5;
  s.posed_mapping.front_end.seed = 7;
  s.placement.spacing_m = 7.5;
  s.recognizer.svm.log2_c = {1, 2};
  s.location.likelihood = LikelihoodSource::kDecision;
  s.filter.p_stay = 0.5;
  s.experiment.seed = 1ull << 40;
  s.experiment.recognizer_conditions = {"acquisition"};
  const nlohmann::json json = PipelineSettingsToJson(s);
  EXPECT_EQ(json["synthesis"]["window_depth"], "mean");
  EXPECT_EQ(json["synthesis_method"], "paper");
  const PipelineSettings back = PipelineSettingsFromJson(json, "s.json");
  EXPECT_EQ(PipelineSettingsToJson(back), json);
  EXPECT_EQ(back.experiment.seed, 1ull << 40);
  EXPECT_EQ(back.mapping.relative_pose.solver, RelativePoseSolver::kFivePoint);
  EXPECT_EQ(back.posed_mapping.pair_window, 5);
  // The Build map job takes both mapping sections.
  EXPECT_EQ(BuildMapSettingsFor(back, "m").posed.pair_window, 5);
  EXPECT_EQ(BuildMapSettingsFor(back, "m").mapping.tracker.lk_window_px, 11);
}

TEST(PipelineSettings, APartialTreeChangesOnlyItsFields) {
  const PipelineSettings s = PipelineSettingsFromJson(
      {{"synthesis", {{"sky_visibility_candidates", 32}}}, {"placement", {{"spacing_m", 5.0}}}},
      "s.json");
  PipelineSettings expected;
  expected.synthesis.sky_visibility_candidates = 32;
  expected.placement.spacing_m = 5.0;
  EXPECT_EQ(PipelineSettingsToJson(s), PipelineSettingsToJson(expected));
  // The quick preset is the base of the other fields.
  const PipelineSettings quick = PipelineSettingsFromJson(
      {{"experiment", {{"quick", true}}}, {"views", {{"width", 200}}}}, "s.json");
  EXPECT_EQ(quick.views.width, 200);
  EXPECT_EQ(quick.views.height, 120);
  EXPECT_EQ(quick.experiment.acquisition_width, 512);
}

TEST(PipelineSettings, RefusesUnknownFieldsWrongTypesAndValuesOutOfRange) {
  struct Case {
    nlohmann::json json;
    std::string field;
    std::string words;
  };
  const std::vector<Case> cases = {
      {{{"synthesys", nlohmann::json::object()}}, "synthesys", "unknown setting"},
      {{{"synthesis", {{"sky_visibilty_candidates", 3}}}},
       "synthesis.sky_visibilty_candidates",
       "unknown setting"},
      {{{"mapping", {{"tracker", {{"lk_windows", 3}}}}}},
       "mapping.tracker.lk_windows",
       "unknown setting"},
      {{{"views", {{"width", "wide"}}}}, "views.width", ""},
      {{{"views", {{"width", 320.5}}}}, "views.width", ""},
      {{{"views", 5}}, "views", ""},
      {{{"filter", {{"wrap_around", 1}}}}, "filter.wrap_around", ""},
      {{{"experiment", {{"seed", -1}}}}, "experiment.seed", "non-negative integer"},
      {{{"synthesis", {{"source_choice", "random"}}}},
       "synthesis.source_choice",
       "unknown value 'random' (nearest, angle)"},
      {{{"views", {{"hfov_deg", 200}}}}, "views.hfov_deg", "must be in (10, 170)"},
      {{{"posed_mapping", {{"pair_window", 0}}}},
       "posed_mapping.pair_window",
       "must be at least 1"},
      {{{"filter", {{"nonzero_epsilon", 2}}}}, "filter.nonzero_epsilon", "must be in (0, 1)"},
      {{{"experiment", {{"test_condition", "mars"}}}},
       "experiment.test_condition",
       "not a condition preset"},
  };
  for (const Case& c : cases) {
    const InputError e = RefusalOf(c.json);
    EXPECT_EQ(e.file(), "s.json") << c.json.dump();
    EXPECT_EQ(e.field(), c.field) << c.json.dump() << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
  }
}

TEST(PipelineSettings, ViewOptionsComeFromTheViewsAndTheMethod) {
  PipelineSettings s;
  s.views = {200, 100, 60, 16};
  const SynthesisOptions ours = ViewSynthesisOptions(s);
  EXPECT_EQ(ours.camera.width(), 200);
  EXPECT_EQ(ours.window_px, 16);
  EXPECT_EQ(ours.source_choice, SourceChoice::kAngle);
  EXPECT_TRUE(ours.ground_source_nearest);
  EXPECT_EQ(ours.window_depth, WindowDepth::kFrontSurface);
  EXPECT_GT(ours.line_of_sight_candidates, 0);
  s.synthesis_method = SynthesisMethod::kPaper;
  EXPECT_EQ(ViewSynthesisOptions(s).source_choice, SourceChoice::kNearest);
  EXPECT_EQ(ViewSynthesisOptions(s).window_depth, WindowDepth::kMean);
  EXPECT_EQ(ViewSynthesisOptions(s).line_of_sight_candidates, 0);
  EXPECT_EQ(ViewScalingOptions(s).window_px, 16);
  EXPECT_EQ(ViewScalingOptions(s).camera.height(), 100);
}

TEST(PipelineSettings, ProjectsReadTheTreeOrTheirOldDemoSettings) {
  nlohmann::json settings = {{"demo", {{"view_width", 400}, {"window_px", 16}}}};
  EXPECT_EQ(PipelineSettingsFromProject(settings, "p.vsproj").views.width, 400);
  settings["pipeline"] = {{"views", {{"width", 240}}}};
  EXPECT_EQ(PipelineSettingsFromProject(settings, "p.vsproj").views.width, 240);
  settings["pipeline"] = {{"views", {{"widht", 240}}}};
  try {
    PipelineSettingsFromProject(settings, "p.vsproj");
    ADD_FAILURE() << "a misspelt field was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "p.vsproj");
    EXPECT_EQ(e.field(), "settings.pipeline.views.widht");
  }
}

}  // namespace
}  // namespace viewseq
