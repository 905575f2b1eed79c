#include "widgets/studio_project.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/project_file.h"
#include "engine/route/route.h"
#include "engine/route/route_files.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

bool StudioProject::operator==(const StudioProject& other) const {
  return name == other.name && dataset == other.dataset && map == other.map &&
         views == other.views && views_dirs == other.views_dirs && world == other.world &&
         routes == other.routes && settings == other.settings;
}

nlohmann::json RouteToStudioJson(const StudioRoute& r) {
  return StoredRouteToJson(ToStoredRoute(r));
}

nlohmann::json RoutesToJson(const std::vector<StudioRoute>& routes) {
  nlohmann::json list = nlohmann::json::array();
  for (const StudioRoute& r : routes) list.push_back(RouteToStudioJson(r));
  return {{"routes", list}};
}

std::vector<StudioRoute> RoutesFromJson(const nlohmann::json& json, const std::string& source) {
  std::vector<StudioRoute> routes;
  for (const StoredRoute& s : StoredRoutesFromJson(json, source)) {
    routes.push_back(FromStoredRoute(s));
  }
  return routes;
}

void WriteStudioProject(const StudioProject& project, const fs::path& file) {
  Project p;
  p.file = fs::absolute(file);
  p.name = project.name;
  p.world = project.world;
  p.dataset_dir = project.dataset;
  p.map_dir = project.map;
  for (const StudioRoute& r : project.routes) p.routes.push_back(RouteToStudioJson(r));
  p.views_dirs = project.views_dirs;
  if (!project.views.empty()) p.views_dirs["*"] = project.views;
  p.settings = project.settings;
  WriteProject(p, p.file);
}

StudioProject ReadStudioProject(const fs::path& file) {
  const Project p = ReadProject(file);
  StudioProject out;
  out.file = p.file;
  out.name = p.name;
  out.world = p.world;
  out.dataset = p.dataset_dir;
  out.map = p.map_dir;
  out.views_dirs = p.views_dirs;
  if (auto it = out.views_dirs.find("*"); it != out.views_dirs.end()) {
    out.views = it->second;
    out.views_dirs.erase(it);
  }
  out.settings = p.settings;
  int next_id = 1;
  for (std::size_t i = 0; i < p.routes.size(); ++i) {
    StudioRoute r = FromStoredRoute(StoredRouteFromJson(
        p.routes[i], p.file.string(), "routes[" + std::to_string(i) + "]", next_id));
    next_id = std::max(next_id, r.id) + 1;
    out.routes.push_back(std::move(r));
  }
  return out;
}

}  // namespace viewseq::widgets
