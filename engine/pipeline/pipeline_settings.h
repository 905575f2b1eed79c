#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/geometry/camera.h"
#include "engine/localization/location_models.h"
#include "engine/localization/markov_filter.h"
#include "engine/mapping/posed_map.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/pipeline/experiment.h"
#include "engine/recognition/object_recognizer.h"
#include "engine/recognition/window_features.h"
#include "engine/route/placement.h"
#include "engine/synthesis/synthesis_options.h"

namespace viewseq {

// The generated views: a pinhole camera without distortion and the window grid of synthesis,
// records and object recognition.
struct ViewSettings {
  int width = 320;
  int height = 240;
  double hfov_deg = 80;
  int window_px = 20;

  Camera ToCamera() const { return Camera::PinholeFromHfov(width, height, hfov_deg); }
  // Throws OptionsError naming the field.
  void Check() const;
};

// The settings of the experiment itself (Sec. V), beyond the modules' options: the seed, the
// simulated acquisition, the recogniser's training images and the evaluation traversal. The
// fields and their meaning are ExperimentOptions' (engine/pipeline/experiment.h).
struct ExperimentSettings {
  std::uint64_t seed = 1;
  bool quick = false;
  int acquisition_frames = 0;
  int acquisition_width = 1024;
  int acquisition_height = 512;
  double acquisition_spacing_m = 0.3;
  std::vector<std::string> recognizer_conditions = {"acquisition", "test-b"};
  std::string recognizer_test_condition = "test-a";
  std::string recognizer_poses = "campus";
  double recognizer_route_clearance_m = 5.0;
  int recognizer_images_per_condition = 12;
  int recognizer_jitter_copies = 2;
  PhotometricJitter recognizer_jitter;
  std::string test_condition = "test-a";
  double test_lateral_offset_m = 0.3;
  double test_heading_jitter_deg = 2.0;
  int inputs_per_location = 5;
  double input_spacing_m = 0.3;
  int scaling_source_location = -1;
  bool sensitivity = false;
};

// The one settings tree of the pipeline: every job (the experiment, the command line's
// commands and the studio's jobs) takes its options from here, so the same tree gives the
// same views everywhere. It nests the modules' own Options; their fields keep their names
// in the JSON form (docs/formats.md, "Pipeline settings").
struct PipelineSettings {
  ViewSettings views;
  // ours (the library defaults of `synthesis`) or paper, whose rules are applied over
  // `synthesis` when views are generated (ViewSynthesisOptions).
  SynthesisMethod synthesis_method = SynthesisMethod::kOurs;
  // The camera and window of `synthesis` and `scaling` are not part of the tree: they come
  // from `views`.
  SynthesisOptions synthesis;
  ScalingOptions scaling;
  MappingOptions mapping;
  // Maps from posed images (`viewseq map --posed`, Strecha scenes; the Build map job for a
  // dataset with known poses).
  PosedMapOptions posed_mapping;
  PlacementOptions placement;
  FeatureOptions features;
  ObjectRecognizerOptions recognizer;
  LocationModelsOptions location;
  MarkovFilterOptions filter;
  ExperimentSettings experiment;

  // Checks every section; throws OptionsError naming the field with its section
  // ("option 'synthesis.window_depth' ...").
  void Check() const;
  // The quick preset of the experiment (ExperimentOptions::Quick): small images, few frames.
  static PipelineSettings Quick();
};

// The JSON form: one object per section, every field written.
nlohmann::json PipelineSettingsToJson(const PipelineSettings& settings);
// Reads a (possibly partial) tree over `base`: absent sections and fields keep base's values;
// `"experiment": {"quick": true}` starts from the quick preset instead. Throws InputError
// naming `file` and the field path (under `field_path`) for an unknown section or field, a
// value of the wrong type, an unknown name, and values that Check() refuses.
PipelineSettings PipelineSettingsFromJson(const nlohmann::json& json, const std::string& file,
                                          const std::string& field_path = "",
                                          const PipelineSettings& base = {});
// Reads a settings file (the JSON form). Throws IoError, InputError as above.
PipelineSettings ReadPipelineSettings(const std::filesystem::path& file);

// The project's pipeline settings: its `settings.pipeline` tree, or for projects written
// before the tree the experiment fields of `settings.demo`; the defaults when neither is
// there. Throws InputError naming `source` and the field.
PipelineSettings PipelineSettingsFromProject(const nlohmann::json& project_settings,
                                             const std::string& source);

// What the jobs take from the tree. The synthesis options of generated views (the method's
// rules applied, camera and window from `views`), those of the scaling baseline, and the
// experiment's options; every job that generates views goes through these.
SynthesisOptions ViewSynthesisOptions(const PipelineSettings& settings);
ScalingOptions ViewScalingOptions(const PipelineSettings& settings);
ExperimentOptions ExperimentOptionsFor(const PipelineSettings& settings);
// The tree of `options` (the inverse of ExperimentOptionsFor).
PipelineSettings SettingsOfExperiment(const ExperimentOptions& options);

}  // namespace viewseq
