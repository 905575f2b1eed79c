#include "engine/pipeline/build_map.h"

#include "engine/mapping/map_io.h"

namespace viewseq {

void BuildMapSettings::Check() const {
  if (method != MapMethod::kPosed) mapping.Check();
  if (method != MapMethod::kVisualOdometry) posed.Check();
}

BuildMapSettings BuildMapSettingsFor(const PipelineSettings& settings,
                                     const std::filesystem::path& out) {
  BuildMapSettings build;
  build.mapping = settings.mapping;
  build.posed = settings.posed_mapping;
  build.out = out;
  return build;
}

MapMethod MapMethodFor(const Dataset& dataset) {
  return dataset.HasOdometry() || dataset.per_frame_cameras.empty() ? MapMethod::kVisualOdometry
                                                                    : MapMethod::kPosed;
}

BuildMapResult BuildMap(const Dataset& dataset, const BuildMapSettings& settings,
                        const Progress& progress, const MappingObserver& observer) {
  settings.Check();
  BuildMapResult result;
  result.method = settings.method == MapMethod::kAuto ? MapMethodFor(dataset) : settings.method;
  if (result.method == MapMethod::kVisualOdometry) {
    result.map =
        BuildMapFromSequence(dataset, settings.mapping, progress, &result.report, observer);
  } else {
    result.map = BuildPosedMap(dataset, settings.posed, progress, &result.report);
  }
  // The map folder appears only now, complete (a cancellation above leaves nothing).
  progress.ThrowIfCancelled();
  if (!settings.out.empty()) {
    SaveMap(result.map, settings.out);
    result.out = settings.out;
  }
  return result;
}

}  // namespace viewseq
