#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "widgets/route_document.h"

namespace viewseq::widgets {

// What a `.vsproj` file ties together (engine/io/project_file.h, docs/formats.md): the
// dataset, the map, the world it was simulated in, the routes, the generated views and
// settings. Paths are absolute in memory and relative to the project file on disk. Routes are
// stored as the engine's route JSON plus the studio's fields (id, spacing_m, visible,
// editable), which the engine ignores.
struct StudioProject {
  std::filesystem::path file;  // the .vsproj; empty for an unsaved project
  std::string name = "untitled";
  std::filesystem::path dataset;  // dataset folder or Strecha scene; may be empty
  std::filesystem::path map;      // map folder; may be empty
  std::filesystem::path views;    // generated views folder of the selected route; may be empty
  std::map<std::string, std::filesystem::path> views_dirs;  // route name -> views folder
  std::string world;  // world name ("campus") or scene file; may be empty
  std::vector<StudioRoute> routes;
  nlohmann::json settings = nlohmann::json::object();  // view and tool settings

  bool operator==(const StudioProject& other) const;
};

// Reads a project file. Throws InputError naming the file and field when it is malformed,
// IoError when it cannot be read.
StudioProject ReadStudioProject(const std::filesystem::path& file);
// Writes atomically (temporary file + rename), making paths relative to `file`. Throws
// IoError. Does not change `project.file`.
void WriteStudioProject(const StudioProject& project, const std::filesystem::path& file);

// One route object (engine route JSON + studio fields) and a list {"routes": [..]}.
nlohmann::json RouteToStudioJson(const StudioRoute& route);
nlohmann::json RoutesToJson(const std::vector<StudioRoute>& routes);
// Accepts {"routes": [..]}, a bare array, or a single engine route object. Throws InputError
// (file `source`, field) on malformed input.
std::vector<StudioRoute> RoutesFromJson(const nlohmann::json& json, const std::string& source);

}  // namespace viewseq::widgets
