#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace viewseq {

// The current version of the `.vsproj` format; files of other versions are refused.
constexpr int kProjectFormatVersion = 1;

// A ViewSeq project: the dataset, the map, the authored routes and the generated views that
// belong together, plus the settings of the jobs that made them. Paths are absolute in memory
// and written relative to the project file's folder, so a project folder can be moved.
struct Project {
  std::filesystem::path file;  // where it was read from / will be written to
  std::string name;
  std::string world;                   // built-in world name or scene file; may be empty
  std::filesystem::path dataset_dir;   // empty when not set
  std::filesystem::path map_dir;       // empty when not set
  std::vector<nlohmann::json> routes;  // route objects, owned and parsed by engine/route
  std::map<std::string, std::filesystem::path> views_dirs;  // route name -> views folder
  nlohmann::json settings = nlohmann::json::object();       // job options by name

  bool operator==(const Project& other) const = default;
};

// The JSON form (paths relative to `project_folder`):
//   {"format":"viewseq-project","version":1,"name":..,"world":..,"dataset":..,"map":..,
//    "routes":[..],"views":{"route name":"path"},"settings":{..}}
nlohmann::json ProjectToJson(const Project& project, const std::filesystem::path& project_folder);
// Throws InputError naming `file_name` and the field: wrong "format", a "version" other than
// kProjectFormatVersion (the message says which versions are supported), fields of the wrong
// type. Relative paths are resolved against `project_folder`.
Project ProjectFromJson(const nlohmann::json& json, const std::filesystem::path& project_folder,
                        const std::string& file_name);

// Reads a project file; `file` of the result is the absolute path. Throws IoError when
// unreadable, InputError as above.
Project ReadProject(const std::filesystem::path& file);
// Writes `project` to `file` atomically (paths written relative to its folder). Throws IoError.
void WriteProject(const Project& project, const std::filesystem::path& file);
// Writes to `project.file`.
void WriteProject(const Project& project);

}  // namespace viewseq
