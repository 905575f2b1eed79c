#include "engine/route/route_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"

namespace viewseq {

nlohmann::json StoredRouteToJson(const StoredRoute& r) {
  nlohmann::json json = RouteToJson(r.route);
  json["id"] = r.id;
  json["spacing_m"] = r.spacing_m;
  json["visible"] = r.visible;
  json["editable"] = r.editable;
  return json;
}

nlohmann::json StoredRoutesToJson(const std::vector<StoredRoute>& routes) {
  nlohmann::json list = nlohmann::json::array();
  for (const StoredRoute& r : routes) list.push_back(StoredRouteToJson(r));
  return {{"routes", list}};
}

StoredRoute StoredRouteFromJson(const nlohmann::json& item, const std::string& source,
                                const std::string& where, int fallback_id) {
  StoredRoute r;
  r.route = RouteFromJson(item, source, where);
  r.id = fallback_id;
  auto field = [&](const char* name) { return where.empty() ? name : where + "." + name; };
  if (item.contains("id")) {
    const nlohmann::json& id = item["id"];
    if (!id.is_number_integer()) throw InputError(source, 0, field("id"), "must be an integer");
    // Compared as a double: an unsigned 1e19 or a negative id must not wrap into range.
    const double value = id.get<double>();
    if (!(value >= 0 && value <= kMaxStoredRouteId)) {
      throw InputError(source, 0, field("id"),
                       "must be between 0 and " + std::to_string(kMaxStoredRouteId));
    }
    r.id = id.get<int>();
  }
  if (r.route.name.empty()) r.route.name = "route " + std::to_string(fallback_id);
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

std::vector<StoredRoute> StoredRoutesFromJson(const nlohmann::json& json,
                                              const std::string& source) {
  std::vector<StoredRoute> routes;
  if (json.is_object() && json.contains("vertices")) {
    routes.push_back(StoredRouteFromJson(json, source, "", 1));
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
    StoredRoute r =
        StoredRouteFromJson((*list)[i], source, "routes[" + std::to_string(i) + "]", next_id);
    // Ids are at most kMaxStoredRouteId, so this does not overflow.
    next_id = std::max(next_id, r.id) + 1;
    routes.push_back(std::move(r));
  }
  return routes;
}

std::vector<StoredRoute> ReadStoredRoutesJson(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw IoError("cannot open routes file " + path.string());
  }
  // Syntax errors and numbers out of range (1e400) name the file and the line.
  return StoredRoutesFromJson(ReadJsonFile(path), path.string());
}

void WriteStoredRoutesJson(const std::filesystem::path& path,
                           const std::vector<StoredRoute>& routes) {
  // A name read from a CSV may hold bytes that are not UTF-8: written as U+FFFD, not thrown.
  WriteFileAtomically(path, StoredRoutesToJson(routes).dump(
                                2, ' ', false, nlohmann::json::error_handler_t::replace) +
                                "\n");
}

std::vector<StoredRoute> ReadStoredRoutesCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::error_code error;
  if (!in || !std::filesystem::is_regular_file(path, error)) {
    throw IoError("cannot open routes file " + path.string());
  }
  const std::string file = path.string();
  std::string line;
  int line_no = 0;
  std::vector<StoredRoute> routes;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (line_no == 1 && line.rfind("route", 0) == 0) continue;  // header
    std::stringstream ss(line);
    std::string name, xs, ys;
    if (!std::getline(ss, name, ',') || !std::getline(ss, xs, ',') || !std::getline(ss, ys, ',')) {
      throw InputError(file, line_no, "route,x,y", "expected three comma-separated fields");
    }
    // strtod, not stod: stod refuses the subnormal numbers the writer writes (ERANGE on
    // underflow); an overflow reads as infinity and is refused as not finite.
    auto number = [&](const std::string& text, const char* field) {
      char* end = nullptr;
      const double v = text.empty() ? 0 : std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
        throw InputError(file, line_no, field, "'" + text + "' is not a finite number");
      }
      return v;
    };
    const Eigen::Vector2d p(number(xs, "x"), number(ys, "y"));
    if (routes.empty() || routes.back().route.name != name) {
      StoredRoute r;
      r.id = static_cast<int>(routes.size()) + 1;
      r.route.name = name;
      routes.push_back(r);
    }
    routes.back().route.vertices.push_back(p);
  }
  if (routes.empty()) throw InputError(file, line_no, "route", "no vertices in the file");
  return routes;
}

namespace {

// The shortest text that reads back as the same double (a fixed precision of 10 digits wrote
// 1.797693135e+308 for the largest double, which its reader refused as out of range).
std::string Number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace

void WriteStoredRoutesCsv(const std::filesystem::path& path,
                          const std::vector<StoredRoute>& routes) {
  std::string out = "route,x,y\n";
  for (const StoredRoute& r : routes) {
    // A comma or a line feed would end the field or the row: written as a space (a carriage
    // return inside a name is read back as it is; only one ending a line is dropped, and a name
    // never ends a line). A leading '#' would make the row a comment: a space goes before it.
    std::string name = r.route.name;
    std::replace_if(
        name.begin(), name.end(), [](char c) { return c == ',' || c == '\n'; }, ' ');
    if (!name.empty() && name[0] == '#') name.insert(name.begin(), ' ');
    for (const Eigen::Vector2d& v : r.route.vertices) {
      out += name + ',' + Number(v.x()) + ',' + Number(v.y()) + '\n';
    }
  }
  WriteFileAtomically(path, out);
}

}  // namespace viewseq
