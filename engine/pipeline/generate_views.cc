#include "engine/pipeline/generate_views.h"

namespace viewseq {

RouteFoldersOptions GenerateViewsOptionsForProject(const nlohmann::json& project_settings,
                                                   const std::string& project_file,
                                                   const std::filesystem::path& map_dir,
                                                   const std::filesystem::path& dataset_dir,
                                                   const std::string& world, const Route& route,
                                                   double route_spacing_m,
                                                   std::uint64_t test_stream) {
  RouteFoldersOptions options;
  options.map_dir = map_dir;
  options.dataset_dir = dataset_dir;
  options.world = world;
  options.route = route;
  options.test_stream = test_stream;
  options.experiment =
      ExperimentOptionsFor(PipelineSettingsFromProject(project_settings, project_file));
  // The studio draws each route with its own spacing, which wins over the tree's.
  options.experiment.placement.spacing_m = route_spacing_m;
  return options;
}

}  // namespace viewseq
