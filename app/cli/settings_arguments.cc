#include "app/cli/settings_arguments.h"

#include <set>
#include <string>

#include "app/cli/command_demo_args.h"
#include "app/cli/flow_point_arguments.h"
#include "app/cli/synthesis_arguments.h"
#include "engine/io/json_util.h"

namespace viewseq::cli {

OptionSpec SettingsOptionSpec() {
  return {"settings", "FILE",
          "pipeline settings tree (JSON, docs/formats.md \"Pipeline settings\"); the flags "
          "override it",
          ""};
}

PipelineSettings SettingsFromArgs(const Args& args) {
  PipelineSettings settings = args.Has("quick") ? PipelineSettings::Quick() : PipelineSettings();
  if (auto file = args.Get("settings")) {
    settings = PipelineSettingsFromJson(ReadJsonFile(*file), *file, "", settings);
  }
  ApplySettingsArgs(args, &settings);
  settings.Check();
  return settings;
}

void ApplySettingsArgs(const Args& args, PipelineSettings* settings) {
  PipelineSettings& s = *settings;
  s.views.window_px = static_cast<int>(args.GetInt("window", s.views.window_px));
  s.views.window_px = static_cast<int>(args.GetInt("window-px", s.views.window_px));
  s.views.hfov_deg = args.GetDouble("hfov", s.views.hfov_deg);
  // `--method proposed` (synth, generate) keeps the tree's method; demo and study check the
  // name themselves.
  if (auto method = args.Get("method"); method && (*method == "ours" || *method == "paper")) {
    s.synthesis_method = SynthesisMethodFromName(*method);
  }
  SynthesisOptions& o = s.synthesis;
  o.min_points_per_window = static_cast<int>(args.GetInt("min-points", o.min_points_per_window));
  o.near_m = args.GetDouble("near", o.near_m);
  o.far_m = args.GetDouble("far", o.far_m);
  o.sky_max_angle_deg = args.GetDouble("sky-angle", o.sky_max_angle_deg);
  ApplySynthesisRuleArgs(args, &o);
  s.scaling.nominal_depth_m = args.GetDouble("nominal-depth", s.scaling.nominal_depth_m);
  PlacementOptions& p = s.placement;
  p.spacing_m = args.GetDouble("spacing", p.spacing_m);
  p.turn_threshold_deg = args.GetDouble("turn-threshold", p.turn_threshold_deg);
  p.training_views = static_cast<int>(args.GetInt("training-views", p.training_views));
  p.training_spacing_m = args.GetDouble("training-spacing", p.training_spacing_m);
  MappingOptions& m = s.mapping;
  m.min_track_length = static_cast<int>(args.GetInt("min-track", m.min_track_length));
  m.tracker.features_per_bucket =
      static_cast<int>(args.GetInt("features-per-bucket", m.tracker.features_per_bucket));
  m.tracker.max_features = static_cast<int>(args.GetInt("max-features", m.tracker.max_features));
  m.min_parallax_deg = args.GetDouble("min-parallax", m.min_parallax_deg);
  ApplyFlowPointArgs(args, &m);
  ApplyLearningArgs(args, s);
  ExperimentSettings& x = s.experiment;
  x.seed = static_cast<std::uint64_t>(args.GetInt("seed", static_cast<long long>(x.seed)));
  if (args.Has("encoding")) {
    s.location.encoding = ParseOptionValue(args, "encoding", "", LocationEncodingFromName);
  }
  x.inputs_per_location =
      static_cast<int>(args.GetInt("inputs-per-location", x.inputs_per_location));
  if (args.Has("sensitivity")) x.sensitivity = true;
}

Camera ViewCameraFromArgs(const Args& args, const PipelineSettings& settings) {
  if (!args.Has("camera")) return settings.views.ToCamera();
  return ParseOptionValue(args, "camera", "", [](const std::string& text) {
    const Camera camera = Camera::Parse(text);
    CheckImagePixels(camera);
    return camera;
  });
}

std::vector<OptionSpec> WithAllSettingsOptions(std::vector<OptionSpec> own) {
  const std::vector<OptionSpec> views = {
      {"quick", "", "start from the quick preset", ""},
      {"window", "PX", "views: window edge (= --window-px)", "20"},
      {"window-px", "PX", "views: window edge", "20"},
      {"hfov", "DEG", "views: horizontal field of view", "80"},
      {"method", "NAME", "synthesis method: ours or paper", "ours"},
      {"min-points", "N", "synthesis: points a window needs for a plane", "1"},
      {"near", "M", "synthesis: nearest point depth used", "0.5"},
      {"far", "M", "synthesis: farthest point depth used", "200"},
      {"sky-angle", "DEG", "synthesis: angle limit of the rotation-only rule", "5"},
      {"nominal-depth", "M", "scaling: scene depth of the scaling formula", "20"},
      {"spacing", "M", "placement: location spacing along the route", "10"},
      {"turn-threshold", "DEG", "placement: heading change that makes a vertex a turn", "20"},
      {"training-views", "N", "placement: training viewpoints per location", "5"},
      {"training-spacing", "M", "placement: spacing of the training viewpoints", "0.3"},
      {"seed", "N", "experiment: seed of the world, the noise and the SVMs", "1"},
      {"encoding", "NAME", "location: onehot or probabilities", "onehot"},
      {"inputs-per-location", "N", "experiment: test inputs around each location", "5"},
      {"sensitivity", "", "experiment: also the sensitivity table", ""},
  };
  own.insert(own.end(), views.begin(), views.end());
  // The build and learning flags, without the ones above a second time.
  std::vector<OptionSpec> rest = WithExperimentBuildOptions(WithLearningOptions({}));
  std::set<std::string> names;
  for (const OptionSpec& o : own) names.insert(o.name);
  for (const OptionSpec& o : rest) {
    if (names.insert(o.name).second) own.push_back(o);
  }
  return own;
}

}  // namespace viewseq::cli
