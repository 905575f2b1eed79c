#include "widgets/studio_project.h"

#include <algorithm>

#include "engine/core/error.h"
#include "engine/route/route.h"
#include "engine/route/route_files.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

bool StudioProject::operator==(const StudioProject& other) const {
  Project mine = io;
  Project theirs = other.io;
  mine.file.clear();
  theirs.file.clear();
  return mine == theirs && routes == other.routes;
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
  Project p = project.io;
  p.routes.clear();
  for (const StudioRoute& r : project.routes) p.routes.push_back(RouteToStudioJson(r));
  WriteProject(p, file);
}

StudioProject ReadStudioProject(const fs::path& file) {
  StudioProject out;
  out.io = ReadProject(file);
  int next_id = 1;
  for (std::size_t i = 0; i < out.io.routes.size(); ++i) {
    StudioRoute r = FromStoredRoute(StoredRouteFromJson(
        out.io.routes[i], out.io.file.string(), "routes[" + std::to_string(i) + "]", next_id));
    next_id = std::max(next_id, r.id) + 1;
    out.routes.push_back(std::move(r));
  }
  out.io.routes.clear();
  return out;
}

}  // namespace viewseq::widgets
