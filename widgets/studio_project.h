#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "widgets/route_document.h"

namespace viewseq::widgets {

// What a `.vsproj` file ties together (docs/formats.md, "Studio project"): the dataset, the
// map, the world it was simulated in, the routes, the generated views and settings. Paths
// are absolute in memory and relative to the project file on disk.
struct StudioProject {
  std::filesystem::path file;     // the .vsproj; empty for an unsaved project
  std::string name = "untitled";
  std::filesystem::path dataset;  // dataset folder or Strecha scene; may be empty
  std::filesystem::path map;      // map folder; may be empty
  std::filesystem::path views;    // generated views folder; may be empty
  std::string world;              // world name ("campus") or scene file; may be empty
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

nlohmann::json RoutesToJson(const std::vector<StudioRoute>& routes);
// Throws InputError (file `source`, field) on malformed input.
std::vector<StudioRoute> RoutesFromJson(const nlohmann::json& json, const std::string& source);

// Writes `text` to `path` atomically. Throws IoError.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace viewseq::widgets
