#include "widgets/studio_project.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/project_file.h"
#include "engine/route/route.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;

bool StudioProject::operator==(const StudioProject& other) const {
  return name == other.name && dataset == other.dataset && map == other.map &&
         views == other.views && views_dirs == other.views_dirs && world == other.world &&
         routes == other.routes && settings == other.settings;
}

nlohmann::json RouteToStudioJson(const StudioRoute& r) {
  Route route;
  route.name = r.name.toStdString();
  route.vertices = r.vertices;
  nlohmann::json json = RouteToJson(route);
  json["id"] = r.id;
  json["spacing_m"] = r.spacing_m;
  json["visible"] = r.visible;
  json["editable"] = r.editable;
  return json;
}

nlohmann::json RoutesToJson(const std::vector<StudioRoute>& routes) {
  nlohmann::json list = nlohmann::json::array();
  for (const StudioRoute& r : routes) list.push_back(RouteToStudioJson(r));
  return {{"routes", list}};
}

namespace {

StudioRoute StudioRouteFromJson(const nlohmann::json& item, const std::string& source,
                                const std::string& where, int fallback_id) {
  const Route route = RouteFromJson(item, source, where);
  StudioRoute r;
  r.name = QString::fromStdString(route.name.empty() ? "route " + std::to_string(fallback_id)
                                                     : route.name);
  r.vertices = route.vertices;
  r.id = fallback_id;
  auto field = [&](const char* name) { return where.empty() ? name : where + "." + name; };
  if (item.contains("id")) {
    if (!item["id"].is_number_integer())
      throw InputError(source, 0, field("id"), "must be an integer");
    r.id = item["id"].get<int>();
  }
  if (item.contains("spacing_m")) {
    const nlohmann::json& s = item["spacing_m"];
    if (!s.is_number() || !(s.get<double>() > 0) || !std::isfinite(s.get<double>())) {
      throw InputError(source, 0, field("spacing_m"), "must be a positive number");
    }
    r.spacing_m = s.get<double>();
  }
  for (const char* flag : {"visible", "editable"}) {
    if (item.contains(flag) && !item[flag].is_boolean()) {
      throw InputError(source, 0, field(flag), "must be true or false");
    }
  }
  r.visible = item.value("visible", true);
  r.editable = item.value("editable", true);
  return r;
}

}  // namespace

std::vector<StudioRoute> RoutesFromJson(const nlohmann::json& json, const std::string& source) {
  std::vector<StudioRoute> routes;
  if (json.is_object() && json.contains("vertices")) {
    routes.push_back(StudioRouteFromJson(json, source, "", 1));
    return routes;
  }
  const nlohmann::json* list = &json;
  if (json.is_object()) {
    if (!json.contains("routes")) throw InputError(source, 0, "routes", "is missing");
    list = &json["routes"];
  }
  if (!list->is_array()) throw InputError(source, 0, "routes", "must be an array");
  int next_id = 1;
  for (std::size_t i = 0; i < list->size(); ++i) {
    StudioRoute r =
        StudioRouteFromJson((*list)[i], source, "routes[" + std::to_string(i) + "]", next_id);
    next_id = std::max(next_id, r.id) + 1;
    routes.push_back(std::move(r));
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
    StudioRoute r = StudioRouteFromJson(p.routes[i], p.file.string(),
                                        "routes[" + std::to_string(i) + "]", next_id);
    next_id = std::max(next_id, r.id) + 1;
    out.routes.push_back(std::move(r));
  }
  return out;
}

}  // namespace viewseq::widgets
