#include "engine/pipeline/pipeline_settings.h"

#include <set>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/io/json_util.h"
#include "engine/pipeline/experiment_stages.h"

namespace viewseq {
namespace {

// The names of an enum's values in the JSON form.
template <typename E>
using EnumNames = std::vector<std::pair<E, const char*>>;

const EnumNames<WindowDepth> kWindowDepths = {{WindowDepth::kMean, "mean"},
                                              {WindowDepth::kFrontSurface, "front_surface"}};
const EnumNames<SourceChoice> kSourceChoices = {{SourceChoice::kNearest, "nearest"},
                                                {SourceChoice::kAngle, "angle"}};
const EnumNames<SynthesisMethod> kSynthesisMethods = {{SynthesisMethod::kOurs, "ours"},
                                                      {SynthesisMethod::kPaper, "paper"}};
const EnumNames<RelativePoseSolver> kSolvers = {{RelativePoseSolver::kEightPoint, "eight_point"},
                                                {RelativePoseSolver::kFivePoint, "five_point"}};
const EnumNames<LocationEncoding> kEncodings = {
    {LocationEncoding::kOneHot, "onehot"}, {LocationEncoding::kProbabilities, "probabilities"}};
const EnumNames<LikelihoodSource> kLikelihoods = {{LikelihoodSource::kProbability, "probability"},
                                                  {LikelihoodSource::kDecision, "decision"}};

// Writes the fields a section's Fields() visits into a JSON object.
class JsonWriter {
 public:
  template <typename T>
  void operator()(const char* key, T& value) {
    json_[key] = value;
  }
  template <typename E>
  void operator()(const char* key, E& value, const EnumNames<E>& names) {
    for (const auto& [v, name] : names) {
      if (v == value) json_[key] = name;
    }
  }
  template <typename Visit>
  void Object(const char* key, Visit&& visit) {
    JsonWriter sub;
    visit(sub);
    json_[key] = std::move(sub.json_);
  }
  nlohmann::json Take() { return std::move(json_); }

 private:
  nlohmann::json json_ = nlohmann::json::object();
};

// Reads the fields a section's Fields() visits from a JSON object; absent fields keep their
// values, unknown ones are refused (a misspelt field would otherwise be ignored silently).
class JsonReader {
 public:
  explicit JsonReader(JsonView view) : view_(std::move(view)) {
    if (!view_.IsObject()) view_.Fail("must be an object");
  }
  void operator()(const char* key, int& value) {
    if (Visit(key)) value = view_.Int(key);
  }
  void operator()(const char* key, double& value) {
    if (Visit(key)) value = view_.Double(key);
  }
  void operator()(const char* key, bool& value) {
    if (Visit(key)) value = view_.Bool(key);
  }
  void operator()(const char* key, std::string& value) {
    if (Visit(key)) value = view_.String(key);
  }
  void operator()(const char* key, unsigned long long& value) { ReadUnsigned(key, value); }
  void operator()(const char* key, unsigned long& value) { ReadUnsigned(key, value); }
  void operator()(const char* key, std::vector<double>& value) {
    if (!Visit(key)) return;
    const JsonView array = view_.Array(key);
    value.clear();
    for (std::size_t i = 0; i < array.size(); ++i) value.push_back(array.DoubleAt(i));
  }
  void operator()(const char* key, std::vector<std::string>& value) {
    if (!Visit(key)) return;
    const JsonView array = view_.Array(key);
    value.clear();
    for (std::size_t i = 0; i < array.size(); ++i) value.push_back(array.StringAt(i));
  }
  template <typename E>
  void operator()(const char* key, E& value, const EnumNames<E>& names) {
    if (!Visit(key)) return;
    const std::string text = view_.String(key);
    std::string list;
    for (const auto& [v, name] : names) {
      if (text == name) {
        value = v;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    view_.Fail(key, "unknown value '" + text + "' (" + list + ")");
  }
  template <typename Visit>
  void Object(const char* key, Visit&& visit) {
    if (!this->Visit(key)) return;
    JsonReader sub(view_.Object(key));
    visit(sub);
    sub.RefuseUnknown();
  }
  void RefuseUnknown() const {
    for (const auto& item : view_.value().items()) {
      if (!known_.count(item.key())) view_.Fail(item.key(), "unknown setting");
    }
  }

 private:
  bool Visit(const char* key) {
    known_.insert(key);
    return view_.Has(key);
  }
  template <typename U>
  void ReadUnsigned(const char* key, U& value) {
    if (!Visit(key)) return;
    if (!view_.value()[key].is_number_unsigned()) view_.Fail(key, "must be a non-negative integer");
    value = view_.value()[key].template get<U>();
  }

  JsonView view_;
  std::set<std::string> known_;
};

template <typename V>
void Fields(V& v, ViewSettings& o) {
  v("width", o.width);
  v("height", o.height);
  v("hfov_deg", o.hfov_deg);
  v("window_px", o.window_px);
}

template <typename V>
void Fields(V& v, SynthesisOptions& o) {
  v("window_depth", o.window_depth, kWindowDepths);
  v("front_surface_gap", o.front_surface_gap);
  v("line_of_sight_candidates", o.line_of_sight_candidates);
  v("line_of_sight_fraction", o.line_of_sight_fraction);
  v("line_of_sight_fewest", o.line_of_sight_fewest);
  v("line_of_sight_nearest", o.line_of_sight_nearest);
  v("line_of_sight_view_points", o.line_of_sight_view_points);
  v("occluded_ground_nearby", o.occluded_ground_nearby);
  v("ground_source_nearest", o.ground_source_nearest);
  v("angle_source_reach", o.angle_source_reach);
  v("plane_fit_min_points", o.plane_fit_min_points);
  v("neighbour_depth_min", o.neighbour_depth_min);
  v("neighbour_bracket_reach", o.neighbour_bracket_reach);
  v("near_m", o.near_m);
  v("far_m", o.far_m);
  v("min_points_per_window", o.min_points_per_window);
  v("sky_max_angle_deg", o.sky_max_angle_deg);
  v("bucket_size_m", o.bucket_size_m);
  v("mapping_grid_px", o.mapping_grid_px);
  v("unfilled_gray", o.unfilled_gray);
  v("source_choice", o.source_choice, kSourceChoices);
  v("sky_from_nearest_panorama", o.sky_from_nearest_panorama);
  v("sky_visibility_candidates", o.sky_visibility_candidates);
  v("sky_fewest_points", o.sky_fewest_points);
  v("sky_visibility_margin_px", o.sky_visibility_margin_px);
  v("sky_visibility_column", o.sky_visibility_column);
  v("sky_lift_max_deg", o.sky_lift_max_deg);
  v("sky_above_surface", o.sky_above_surface);
  v("sweep_empty_windows", o.sweep_empty_windows);
  v("sweep_baseline_m", o.sweep_baseline_m);
  v("ground_fallback", o.ground_fallback);
  v("ground_max_source_distance_m", o.ground_max_source_distance_m);
  v("ground_under_planes", o.ground_under_planes);
  v("second_source_candidates", o.second_source_candidates);
  // ground_height_m is NaN ("from the map") by default, which JSON cannot hold: it is set
  // by the flags of the commands that need it, not by the tree.
}

template <typename V>
void Fields(V& v, ScalingOptions& o) {
  v("nominal_depth_m", o.nominal_depth_m);
  v("max_scale", o.max_scale);
  v("mapping_grid_px", o.mapping_grid_px);
}

template <typename V>
void Fields(V& v, TrackerOptions& o) {
  v("bucket_cols", o.bucket_cols);
  v("bucket_rows", o.bucket_rows);
  v("features_per_bucket", o.features_per_bucket);
  v("max_features", o.max_features);
  v("harris_k", o.harris_k);
  v("quality_level", o.quality_level);
  v("min_distance_px", o.min_distance_px);
  v("block_size", o.block_size);
  v("lk_window_px", o.lk_window_px);
  v("lk_levels", o.lk_levels);
  v("forward_backward_px", o.forward_backward_px);
  v("pole_mask_deg", o.pole_mask_deg);
  v("seam_pad_px", o.seam_pad_px);
}

template <typename V>
void Fields(V& v, RelativePoseOptions& o) {
  v("solver", o.solver, kSolvers);
  v("ransac_threshold_deg", o.ransac_threshold_deg);
  v("max_iterations", o.max_iterations);
  v("probability", o.probability);
  v("min_inliers", o.min_inliers);
  v("refine", o.refine);
  v("refine_through_triangulation", o.refine_through_triangulation);
  v("seed", o.seed);
}

template <typename V>
void Fields(V& v, FlowPointOptions& o) {
  v("pair_every", o.pair_every);
  v("baseline_m", o.baseline_m);
  v("long_baseline_m", o.long_baseline_m);
  v("grid_step_deg", o.grid_step_deg);
  v("max_round_trip_px", o.max_round_trip_px);
  v("min_parallax_deg", o.min_parallax_deg);
  v("max_ray_error_px", o.max_ray_error_px);
  v("max_distance_m", o.max_distance_m);
  v("max_latitude_deg", o.max_latitude_deg);
}

template <typename V>
void Fields(V& v, MappingOptions& o) {
  v.Object("tracker", [&](auto& sub) { Fields(sub, o.tracker); });
  v.Object("relative_pose", [&](auto& sub) { Fields(sub, o.relative_pose); });
  v("ransac_threshold_px", o.ransac_threshold_px);
  v("max_reprojection_px", o.max_reprojection_px);
  v("min_motion_parallax_px", o.min_motion_parallax_px);
  v("pose_reference_frames", o.pose_reference_frames);
  v("max_rotation_disagreement_deg", o.max_rotation_disagreement_deg);
  v("min_step_m", o.min_step_m);
  v("user_scale_m", o.user_scale_m);
  v("camera_height_m", o.camera_height_m);
  v("planar_motion", o.planar_motion);
  v("min_track_length", o.min_track_length);
  v("sky_coloured_min_rise_m", o.sky_coloured_min_rise_m);
  v("refine_points_with_all_observations", o.refine_points_with_all_observations);
  v("min_parallax_deg", o.min_parallax_deg);
  v("max_reprojection_deg", o.max_reprojection_deg);
  v("max_point_distance_m", o.max_point_distance_m);
  v("bucket_size_m", o.bucket_size_m);
  v("flow_points", o.flow_points);
  v.Object("flow", [&](auto& sub) { Fields(sub, o.flow); });
  v("keyframe_every", o.keyframe_every);
  v("first_frame", o.first_frame);
  v("max_frames", o.max_frames);
}

template <typename V>
void Fields(V& v, PairFrontEndOptions& o) {
  v("ratio_test", o.ratio_test);
  v("mutual", o.mutual);
  v("ransac_threshold_px", o.ransac_threshold_px);
  v("ransac_iterations", o.ransac_iterations);
  v("min_inliers", o.min_inliers);
  v("refine_scale_px", o.refine_scale_px);
  v("refine_iterations", o.refine_iterations);
  v("seed", o.seed);
}

template <typename V>
void Fields(V& v, PosedMapOptions& o) {
  v("max_features", o.max_features);
  v("ratio_test", o.ratio_test);
  v("pair_window", o.pair_window);
  v("max_epipolar_px", o.max_epipolar_px);
  v("max_reprojection_px", o.max_reprojection_px);
  v("min_parallax_deg", o.min_parallax_deg);
  v("min_observations", o.min_observations);
  v("bucket_size_m", o.bucket_size_m);
  v.Object("front_end", [&](auto& sub) { Fields(sub, o.front_end); });
  v("flow_points", o.flow_points);
  v.Object("flow", [&](auto& sub) { Fields(sub, o.flow); });
  v("flow_baseline_of_spacing", o.flow_baseline_of_spacing);
}

template <typename V>
void Fields(V& v, PlacementOptions& o) {
  v("spacing_m", o.spacing_m);
  v("min_gap_fraction", o.min_gap_fraction);
  v("turn_threshold_deg", o.turn_threshold_deg);
  v("training_views", o.training_views);
  v("training_spacing_m", o.training_spacing_m);
}

template <typename V>
void Fields(V& v, FeatureOptions& o) {
  v("rgb_mean", o.rgb_mean);
  v("edge_density", o.edge_density);
  v("color_spread", o.color_spread);
  v("hue_saturation", o.hue_saturation);
  v("gradient_histogram", o.gradient_histogram);
  v("gradient_bins", o.gradient_bins);
  v("vertical_position", o.vertical_position);
  v("canny_low", o.canny_low);
  v("canny_high", o.canny_high);
}

template <typename V>
void Fields(V& v, SvmTrainOptions& o) {
  v("cross_validate", o.cross_validate);
  v("folds", o.folds);
  v("log2_c", o.log2_c);
  v("log2_gamma", o.log2_gamma);
  v("c", o.c);
  v("gamma", o.gamma);
  v("probability", o.probability);
  v("max_cv_samples", o.max_cv_samples);
  v("cache_mb", o.cache_mb);
  v("epsilon", o.epsilon);
  v("balance_classes", o.balance_classes);
  v("seed", o.seed);
}

template <typename V>
void Fields(V& v, ObjectRecognizerOptions& o) {
  v.Object("svm", [&](auto& sub) { Fields(sub, o.svm); });
  v("max_training_samples", o.max_training_samples);
  v("group_folds", o.group_folds);
}

template <typename V>
void Fields(V& v, LocationModelsOptions& o) {
  v("encoding", o.encoding, kEncodings);
  v("likelihood", o.likelihood, kLikelihoods);
  v("decision_scale", o.decision_scale);
  v.Object("svm", [&](auto& sub) { Fields(sub, o.svm); });
}

template <typename V>
void Fields(V& v, MarkovFilterOptions& o) {
  v("p_stay", o.p_stay);
  v("p_advance", o.p_advance);
  v("likelihood_floor", o.likelihood_floor);
  v("nonzero_epsilon", o.nonzero_epsilon);
  v("wrap_around", o.wrap_around);
}

template <typename V>
void Fields(V& v, PhotometricJitter& o) {
  v("exposure_min", o.exposure_min);
  v("exposure_max", o.exposure_max);
  v("white_balance", o.white_balance);
  v("saturation_min", o.saturation_min);
  v("saturation_max", o.saturation_max);
  v("blur_sigma_max_px", o.blur_sigma_max_px);
}

template <typename V>
void Fields(V& v, ExperimentSettings& o) {
  v("seed", o.seed);
  v("quick", o.quick);
  v("acquisition_frames", o.acquisition_frames);
  v("acquisition_width", o.acquisition_width);
  v("acquisition_height", o.acquisition_height);
  v("acquisition_spacing_m", o.acquisition_spacing_m);
  v("recognizer_conditions", o.recognizer_conditions);
  v("recognizer_test_condition", o.recognizer_test_condition);
  v("recognizer_poses", o.recognizer_poses);
  v("recognizer_route_clearance_m", o.recognizer_route_clearance_m);
  v("recognizer_images_per_condition", o.recognizer_images_per_condition);
  v("recognizer_jitter_copies", o.recognizer_jitter_copies);
  v.Object("recognizer_jitter", [&](auto& sub) { Fields(sub, o.recognizer_jitter); });
  v("test_condition", o.test_condition);
  v("test_lateral_offset_m", o.test_lateral_offset_m);
  v("test_heading_jitter_deg", o.test_heading_jitter_deg);
  v("inputs_per_location", o.inputs_per_location);
  v("input_spacing_m", o.input_spacing_m);
  v("scaling_source_location", o.scaling_source_location);
  v("sensitivity", o.sensitivity);
}

template <typename V>
void Fields(V& v, PipelineSettings& o) {
  v.Object("views", [&](auto& sub) { Fields(sub, o.views); });
  v("synthesis_method", o.synthesis_method, kSynthesisMethods);
  v.Object("synthesis", [&](auto& sub) { Fields(sub, o.synthesis); });
  v.Object("scaling", [&](auto& sub) { Fields(sub, o.scaling); });
  v.Object("mapping", [&](auto& sub) { Fields(sub, o.mapping); });
  v.Object("posed_mapping", [&](auto& sub) { Fields(sub, o.posed_mapping); });
  v.Object("placement", [&](auto& sub) { Fields(sub, o.placement); });
  v.Object("features", [&](auto& sub) { Fields(sub, o.features); });
  v.Object("recognizer", [&](auto& sub) { Fields(sub, o.recognizer); });
  v.Object("location", [&](auto& sub) { Fields(sub, o.location); });
  v.Object("filter", [&](auto& sub) { Fields(sub, o.filter); });
  v.Object("experiment", [&](auto& sub) { Fields(sub, o.experiment); });
}

// Runs `check` and prefixes the field of its OptionsError with `section`.
template <typename Check>
void CheckSection(const std::string& section, Check&& check) {
  try {
    check();
  } catch (const OptionsError& e) {
    const std::string message = e.what();
    const std::string prefix = "option '";
    if (message.rfind(prefix, 0) == 0) {
      throw OptionsError(prefix + section + "." + message.substr(prefix.size()));
    }
    throw OptionsError(section + ": " + message);
  }
}

// An OptionsError of Check() as bad input of `file`, naming the field below `field_path`.
[[noreturn]] void ThrowAsInputError(const OptionsError& e, const std::string& file,
                                    const std::string& field_path) {
  std::string message = e.what(), field;
  const std::string prefix = "option '";
  if (message.rfind(prefix, 0) == 0) {
    const std::size_t close = message.find('\'', prefix.size());
    if (close != std::string::npos) {
      field = message.substr(prefix.size(), close - prefix.size());
      message = message.substr(close + 2);
    }
  }
  std::string path = field_path;
  if (!field.empty()) path += (path.empty() ? "" : ".") + field;
  throw InputError(file, 0, path.empty() ? "(root)" : path, message);
}

}  // namespace

void ViewSettings::Check() const {
  CheckOption(width >= 32 && height >= 24, "width/height", "must be at least 32x24");
  CheckOption(hfov_deg > 10 && hfov_deg < 170, "hfov_deg", "must be in (10, 170)");
  CheckOption(window_px >= 4 && window_px <= std::min(width, height), "window_px",
              "must be in [4, min(width, height)]");
}

void PipelineSettings::Check() const {
  CheckSection("views", [&] { views.Check(); });
  CheckSection("synthesis", [&] { ViewSynthesisOptions(*this).Check(); });
  CheckSection("scaling", [&] { ViewScalingOptions(*this).Check(); });
  CheckSection("mapping", [&] { mapping.Check(); });
  CheckSection("posed_mapping", [&] { posed_mapping.Check(); });
  CheckSection("placement", [&] { placement.Check(); });
  CheckSection("features", [&] { features.Check(); });
  CheckSection("recognizer", [&] { recognizer.Check(); });
  CheckSection("location", [&] { location.Check(); });
  CheckSection("filter", [&] { filter.Check(); });
  // The experiment's own fields (conditions, traversal) are checked by ExperimentOptions.
  CheckSection("experiment", [&] { ExperimentOptionsFor(*this).Check(); });
}

PipelineSettings PipelineSettings::Quick() {
  return SettingsOfExperiment(ExperimentOptions::Quick());
}

nlohmann::json PipelineSettingsToJson(const PipelineSettings& settings) {
  PipelineSettings copy = settings;
  JsonWriter writer;
  Fields(writer, copy);
  return writer.Take();
}

PipelineSettings PipelineSettingsFromJson(const nlohmann::json& json, const std::string& file,
                                          const std::string& field_path,
                                          const PipelineSettings& base) {
  const JsonView view(json, file, field_path);
  PipelineSettings settings = base;
  // The quick preset changes the defaults of several sections; the tree's own values apply
  // over it.
  if (view.Has("experiment") && view.Object("experiment").BoolOr("quick", false)) {
    settings = PipelineSettings::Quick();
  }
  JsonReader reader(view);
  Fields(reader, settings);
  reader.RefuseUnknown();
  try {
    settings.Check();
  } catch (const OptionsError& e) {
    ThrowAsInputError(e, file, field_path);
  }
  return settings;
}

PipelineSettings ReadPipelineSettings(const std::filesystem::path& file) {
  const nlohmann::json json = ReadJsonFile(file);
  return PipelineSettingsFromJson(json, file.string());
}

PipelineSettings PipelineSettingsFromProject(const nlohmann::json& project_settings,
                                             const std::string& source) {
  if (!project_settings.is_object()) return {};
  const JsonView root(project_settings, source, "settings");
  if (root.Has("pipeline")) {
    return PipelineSettingsFromJson(project_settings["pipeline"], source, "settings.pipeline");
  }
  if (!root.Has("demo")) return {};
  // Projects written before the tree: the experiment fields `viewseq demo` recorded.
  const JsonView s = root.Object("demo");
  PipelineSettings o = s.BoolOr("quick", false) ? PipelineSettings::Quick() : PipelineSettings();
  if (s.Has("seed")) {
    if (!s.value()["seed"].is_number_unsigned()) s.Fail("seed", "must be a non-negative integer");
    o.experiment.seed = s.value()["seed"].get<std::uint64_t>();
  }
  o.views.width = s.IntOr("view_width", o.views.width);
  o.views.height = s.IntOr("view_height", o.views.height);
  o.views.hfov_deg = s.DoubleOr("view_hfov_deg", o.views.hfov_deg);
  o.views.window_px = s.IntOr("window_px", o.views.window_px);
  o.experiment.inputs_per_location =
      s.IntOr("inputs_per_location", o.experiment.inputs_per_location);
  if (s.Has("filter")) {
    const JsonView f = s.Object("filter");
    o.filter.p_stay = f.DoubleOr("p_stay", o.filter.p_stay);
    o.filter.p_advance = f.DoubleOr("p_advance", o.filter.p_advance);
    o.filter.likelihood_floor = f.DoubleOr("likelihood_floor", o.filter.likelihood_floor);
    o.filter.nonzero_epsilon = f.DoubleOr("nonzero_epsilon", o.filter.nonzero_epsilon);
    o.filter.wrap_around = f.BoolOr("wrap_around", o.filter.wrap_around);
  }
  if (s.Has("location")) {
    o.location.encoding =
        LocationEncodingFromName(s.Object("location").StringOr("encoding", "onehot"));
  }
  if (s.Has("placement")) {
    const JsonView p = s.Object("placement");
    o.placement.spacing_m = p.DoubleOr("spacing_m", o.placement.spacing_m);
    o.placement.turn_threshold_deg =
        p.DoubleOr("turn_threshold_deg", o.placement.turn_threshold_deg);
    o.placement.training_views = p.IntOr("training_views", o.placement.training_views);
    o.placement.training_spacing_m =
        p.DoubleOr("training_spacing_m", o.placement.training_spacing_m);
  }
  try {
    ExperimentOptionsFor(o).Check();
  } catch (const OptionsError& e) {
    ThrowAsInputError(e, source, "settings.demo");
  }
  return o;
}

SynthesisOptions ViewSynthesisOptions(const PipelineSettings& settings) {
  return ExperimentSynthesisOptions(ExperimentOptionsFor(settings), settings.views.ToCamera());
}

ScalingOptions ViewScalingOptions(const PipelineSettings& settings) {
  return ExperimentScalingOptions(ExperimentOptionsFor(settings), settings.views.ToCamera());
}

ExperimentOptions ExperimentOptionsFor(const PipelineSettings& s) {
  ExperimentOptions o;
  o.view_width = s.views.width;
  o.view_height = s.views.height;
  o.view_hfov_deg = s.views.hfov_deg;
  o.window_px = s.views.window_px;
  o.synthesis_method = s.synthesis_method;
  o.synthesis = s.synthesis;
  o.scaling = s.scaling;
  o.mapping = s.mapping;
  o.placement = s.placement;
  o.features = s.features;
  o.recognizer = s.recognizer;
  o.location = s.location;
  o.filter = s.filter;
  const ExperimentSettings& x = s.experiment;
  o.seed = x.seed;
  o.quick = x.quick;
  o.acquisition_frames = x.acquisition_frames;
  o.acquisition_width = x.acquisition_width;
  o.acquisition_height = x.acquisition_height;
  o.acquisition_spacing_m = x.acquisition_spacing_m;
  o.recognizer_conditions = x.recognizer_conditions;
  o.recognizer_test_condition = x.recognizer_test_condition;
  o.recognizer_poses = x.recognizer_poses;
  o.recognizer_route_clearance_m = x.recognizer_route_clearance_m;
  o.recognizer_images_per_condition = x.recognizer_images_per_condition;
  o.recognizer_jitter_copies = x.recognizer_jitter_copies;
  o.recognizer_jitter = x.recognizer_jitter;
  o.test_condition = x.test_condition;
  o.test_lateral_offset_m = x.test_lateral_offset_m;
  o.test_heading_jitter_deg = x.test_heading_jitter_deg;
  o.inputs_per_location = x.inputs_per_location;
  o.input_spacing_m = x.input_spacing_m;
  o.scaling_source_location = x.scaling_source_location;
  o.sensitivity = x.sensitivity;
  return o;
}

PipelineSettings SettingsOfExperiment(const ExperimentOptions& o) {
  PipelineSettings s;
  s.views = {o.view_width, o.view_height, o.view_hfov_deg, o.window_px};
  s.synthesis_method = o.synthesis_method;
  s.synthesis = o.synthesis;
  s.scaling = o.scaling;
  s.mapping = o.mapping;
  s.placement = o.placement;
  s.features = o.features;
  s.recognizer = o.recognizer;
  s.location = o.location;
  s.filter = o.filter;
  ExperimentSettings& x = s.experiment;
  x.seed = o.seed;
  x.quick = o.quick;
  x.acquisition_frames = o.acquisition_frames;
  x.acquisition_width = o.acquisition_width;
  x.acquisition_height = o.acquisition_height;
  x.acquisition_spacing_m = o.acquisition_spacing_m;
  x.recognizer_conditions = o.recognizer_conditions;
  x.recognizer_test_condition = o.recognizer_test_condition;
  x.recognizer_poses = o.recognizer_poses;
  x.recognizer_route_clearance_m = o.recognizer_route_clearance_m;
  x.recognizer_images_per_condition = o.recognizer_images_per_condition;
  x.recognizer_jitter_copies = o.recognizer_jitter_copies;
  x.recognizer_jitter = o.recognizer_jitter;
  x.test_condition = o.test_condition;
  x.test_lateral_offset_m = o.test_lateral_offset_m;
  x.test_heading_jitter_deg = o.test_heading_jitter_deg;
  x.inputs_per_location = o.inputs_per_location;
  x.input_spacing_m = o.input_spacing_m;
  x.scaling_source_location = o.scaling_source_location;
  x.sensitivity = o.sensitivity;
  return s;
}

}  // namespace viewseq
