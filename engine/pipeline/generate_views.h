#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/pipeline/pipeline_settings.h"
#include "engine/pipeline/route_folders.h"
#include "engine/route/route.h"

namespace viewseq {

// The options of the studio's Jobs > Generate views for one route of a project: the project's
// settings tree (PipelineSettingsFromProject over `project_settings`, naming `project_file` in
// errors) with the route's own location spacing, the project's map, dataset and world.
// GenerateRouteFolders then writes the views. Throws InputError for bad settings.
RouteFoldersOptions GenerateViewsOptionsForProject(const nlohmann::json& project_settings,
                                                   const std::string& project_file,
                                                   const std::filesystem::path& map_dir,
                                                   const std::filesystem::path& dataset_dir,
                                                   const std::string& world, const Route& route,
                                                   double route_spacing_m,
                                                   std::uint64_t test_stream);

}  // namespace viewseq
