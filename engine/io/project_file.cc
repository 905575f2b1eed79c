#include "engine/io/project_file.h"

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

constexpr const char* kProjectFormatName = "viewseq-project";

std::string RelativeTo(const fs::path& path, const fs::path& folder) {
  if (path.empty()) return "";
  const fs::path absolute = fs::absolute(path).lexically_normal();
  const fs::path relative = absolute.lexically_relative(fs::absolute(folder).lexically_normal());
  // Paths on another root (or not expressible) stay absolute.
  return (relative.empty() ? absolute : relative).generic_string();
}

fs::path Resolve(const std::string& text, const fs::path& folder) {
  if (text.empty()) return {};
  const fs::path path(text);
  return (path.is_absolute() ? path : fs::absolute(folder) / path).lexically_normal();
}

}  // namespace

nlohmann::json ProjectToJson(const Project& project, const fs::path& project_folder) {
  nlohmann::json json;
  json["format"] = kProjectFormatName;
  json["version"] = kProjectFormatVersion;
  json["name"] = project.name;
  json["world"] = project.world;
  json["dataset"] = RelativeTo(project.dataset_dir, project_folder);
  json["map"] = RelativeTo(project.map_dir, project_folder);
  json["routes"] = nlohmann::json::array();
  for (const nlohmann::json& route : project.routes) json["routes"].push_back(route);
  json["views"] = nlohmann::json::object();
  for (const auto& [route, folder] : project.views_dirs) {
    json["views"][route] = RelativeTo(folder, project_folder);
  }
  json["settings"] = project.settings.is_null() ? nlohmann::json::object() : project.settings;
  return json;
}

Project ProjectFromJson(const nlohmann::json& json, const fs::path& project_folder,
                        const std::string& file_name) {
  const JsonView view(json, file_name);
  if (!view.IsObject()) view.Fail("a project file must be a JSON object");
  if (!view.Has("format") || view.Member("format").value() != kProjectFormatName) {
    view.Fail("format", "must be \"" + std::string(kProjectFormatName) +
                            "\" (this is not a ViewSeq project file)");
  }
  const int version = view.Int("version");
  if (version != kProjectFormatVersion) {
    view.Fail("version",
              "project format version " + std::to_string(version) +
                  " is not supported; this build reads version " +
                  std::to_string(kProjectFormatVersion) +
                  (version > kProjectFormatVersion ? " (written by a newer ViewSeq)" : ""));
  }
  Project project;
  project.name = view.StringOr("name", "");
  project.world = view.StringOr("world", "");
  project.dataset_dir = Resolve(view.StringOr("dataset", ""), project_folder);
  project.map_dir = Resolve(view.StringOr("map", ""), project_folder);
  if (view.Has("routes")) {
    const JsonView routes = view.Array("routes");
    for (std::size_t i = 0; i < routes.size(); ++i) {
      const JsonView route = routes.At(i);
      if (!route.IsObject()) route.Fail("a route must be a JSON object");
      project.routes.push_back(route.value());
    }
  }
  if (view.Has("views")) {
    const JsonView views = view.Object("views");
    for (const auto& [route, folder] : views.value().items()) {
      project.views_dirs[route] = Resolve(views.String(route), project_folder);
    }
  }
  if (view.Has("settings")) project.settings = view.Object("settings").value();
  return project;
}

Project ReadProject(const fs::path& file) {
  const fs::path absolute = fs::absolute(file).lexically_normal();
  const nlohmann::json json = ReadJsonFile(absolute);
  Project project = ProjectFromJson(json, absolute.parent_path(), absolute.string());
  project.file = absolute;
  return project;
}

void WriteProject(const Project& project, const fs::path& file) {
  const fs::path absolute = fs::absolute(file).lexically_normal();
  WriteJsonFileAtomically(absolute, ProjectToJson(project, absolute.parent_path()));
}

void WriteProject(const Project& project) {
  if (project.file.empty()) throw IoError("project has no file name to write to");
  WriteProject(project, project.file);
}

}  // namespace viewseq
