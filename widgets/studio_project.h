#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/io/project_file.h"
#include "widgets/route_document.h"

namespace viewseq::widgets {

// The studio's project: engine/io's Project, the one project model and `.vsproj` format
// (engine/io/project_file.h, docs/formats.md: the dataset, the map, the world it was simulated
// in, the generated views folders and the settings), with its routes in the studio's editable
// form. In memory `io.routes` stays empty: the routes are `routes`, stored as the engine's
// route JSON plus the studio's fields (id, spacing_m, visible, editable), which the engine
// ignores. Paths are absolute in memory and relative to the project file on disk.
struct StudioProject {
  Project io = [] {
    Project untitled;
    untitled.name = "untitled";
    return untitled;
  }();
  std::vector<StudioRoute> routes;

  // Equal contents; where the project was read from (`io.file`) does not count.
  bool operator==(const StudioProject& other) const;
};

// Reads a project file through engine/io's ReadProject and parses its routes. Throws
// InputError naming the file and field when it is malformed, IoError when it cannot be read.
StudioProject ReadStudioProject(const std::filesystem::path& file);
// Writes through engine/io's WriteProject (atomic, paths relative to `file`). Throws IoError.
// Does not change `project.io.file`.
void WriteStudioProject(const StudioProject& project, const std::filesystem::path& file);

// One route object (engine route JSON + studio fields) and a list {"routes": [..]}.
nlohmann::json RouteToStudioJson(const StudioRoute& route);
nlohmann::json RoutesToJson(const std::vector<StudioRoute>& routes);
// Accepts {"routes": [..]}, a bare array, or a single engine route object. Throws InputError
// (file `source`, field) on malformed input.
std::vector<StudioRoute> RoutesFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace viewseq::widgets
