#pragma once

#include <filesystem>

#include "engine/core/progress.h"
#include "engine/io/dataset.h"
#include "engine/mapping/map.h"
#include "engine/mapping/mapping_report.h"
#include "engine/mapping/posed_map.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/pipeline/pipeline_settings.h"

namespace viewseq {

// How a map is built from a dataset.
enum class MapMethod {
  kAuto,            // kVisualOdometry or kPosed, by the dataset (MapMethodFor)
  kVisualOdometry,  // BuildMapFromSequence: tracking, odometry scale, triangulation
  kPosed,           // BuildPosedMap: the dataset's known poses (Strecha scenes)
};

// The settings of the Build map job.
struct BuildMapSettings {
  MapMethod method = MapMethod::kAuto;
  // Visual odometry; its camera_height_m places the camera over the ground.
  MappingOptions mapping;
  PosedMapOptions posed;
  // The map folder to write (SaveMap: staged and renamed into place). Empty: not written.
  std::filesystem::path out;

  // Checks the options of the method that will run (both for kAuto). Throws OptionsError.
  void Check() const;
};

// The Build map settings of the pipeline's tree: its `mapping` section (the camera height
// among it) and its `posed_mapping` section, kAuto, `out` as given.
BuildMapSettings BuildMapSettingsFor(const PipelineSettings& settings,
                                     const std::filesystem::path& out);

// The method kAuto picks: visual odometry for a sequence with odometry or with one camera for
// every frame, posed maps for per-frame cameras without odometry (a Strecha scene).
MapMethod MapMethodFor(const Dataset& dataset);

struct BuildMapResult {
  Map map;
  MappingReport report;
  MapMethod method = MapMethod::kVisualOdometry;  // the one that ran
  std::filesystem::path out;                      // where the map was written (or empty)
};

// Builds the map of `dataset` with the settings' method and writes it to `settings.out` only
// when it is complete, so a failed or cancelled build leaves a previous map folder as it was.
// `observer` sees the map as it grows (visual odometry only; called on the job's thread).
// Throws OptionsError, InputError and ComputationError as BuildMapFromSequence and
// BuildPosedMap do, IoError when the folder cannot be written, CancelledError.
BuildMapResult BuildMap(const Dataset& dataset, const BuildMapSettings& settings,
                        const Progress& progress, const MappingObserver& observer = {});

}  // namespace viewseq
