#include "engine/route/route.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"

namespace viewseq {
namespace {

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

double FiniteNumber(const nlohmann::json& value, const std::string& file,
                    const std::string& field) {
  if (!value.is_number()) throw InputError(file, 0, field, "must be a number");
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(file, 0, field, "must be a finite number");
  return number;
}

void CheckRouteFinite(const Route& route, const std::string& context) {
  if (!std::isfinite(route.camera_height_m)) {
    throw InputError(context, 0, "camera_height_m", "must be a finite number");
  }
  for (std::size_t i = 0; i < route.vertices.size(); ++i) {
    if (!route.vertices[i].allFinite()) {
      throw InputError(context, 0, "vertices[" + std::to_string(i) + "]", "must be finite numbers");
    }
  }
}

}  // namespace

double Route::Length() const {
  double length = 0;
  for (std::size_t i = 1; i < vertices.size(); ++i)
    length += (vertices[i] - vertices[i - 1]).norm();
  return length;
}

nlohmann::json RouteToJson(const Route& route) {
  CheckRouteFinite(route, "route '" + route.name + "'");
  nlohmann::json vertices = nlohmann::json::array();
  for (const Eigen::Vector2d& v : route.vertices) vertices.push_back({v.x(), v.y()});
  return {{"name", route.name}, {"camera_height_m", route.camera_height_m}, {"vertices", vertices}};
}

Route RouteFromJson(const nlohmann::json& json, const std::string& file_name,
                    const std::string& field_path) {
  if (!json.is_object()) throw InputError(file_name, 0, field_path, "a route must be an object");
  Route route;
  if (json.contains("name")) {
    if (!json["name"].is_string()) {
      throw InputError(file_name, 0, Join(field_path, "name"), "must be a string");
    }
    route.name = json["name"].get<std::string>();
  }
  if (json.contains("camera_height_m") && !json["camera_height_m"].is_null()) {
    route.camera_height_m =
        FiniteNumber(json["camera_height_m"], file_name, Join(field_path, "camera_height_m"));
  }
  const std::string vertices_field = Join(field_path, "vertices");
  if (!json.contains("vertices")) throw InputError(file_name, 0, vertices_field, "is missing");
  const nlohmann::json& vertices = json["vertices"];
  if (!vertices.is_array()) throw InputError(file_name, 0, vertices_field, "must be an array");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::string field = vertices_field + "[" + std::to_string(i) + "]";
    const nlohmann::json& v = vertices[i];
    if (v.is_array()) {
      if (v.size() != 2) throw InputError(file_name, 0, field, "must be [x, y]");
      route.vertices.emplace_back(FiniteNumber(v[0], file_name, field + "[0]"),
                                  FiniteNumber(v[1], file_name, field + "[1]"));
    } else if (v.is_object() && v.contains("x") && v.contains("y")) {
      route.vertices.emplace_back(FiniteNumber(v["x"], file_name, field + ".x"),
                                  FiniteNumber(v["y"], file_name, field + ".y"));
    } else {
      throw InputError(file_name, 0, field, "must be [x, y]");
    }
  }
  return route;
}

Route ReadRoute(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw IoError("cannot read route file '" + path.string() + "'");
  }
  // Syntax errors and numbers out of range (1e400) name the file and the line.
  const nlohmann::json json = ReadJsonFile(path);
  Route route = RouteFromJson(json, path.string());
  if (route.name.empty()) route.name = path.stem().string();
  return route;
}

void WriteRoute(const std::filesystem::path& path, const Route& route) {
  // A unique temporary name (not a fixed "<path>.tmp-route" two writers would share).
  WriteFileAtomically(path, RouteToJson(route).dump(2) + "\n");
}

std::vector<std::string> ValidateRoute(const Route& route) {
  std::vector<std::string> warnings;
  const std::string who = "route '" + route.name + "': ";
  for (std::size_t i = 0; i < route.vertices.size(); ++i) {
    if (!route.vertices[i].allFinite()) {
      warnings.push_back(who + "vertex " + std::to_string(i) + " is not finite");
      return warnings;
    }
  }
  int zero_length = 0;
  for (std::size_t i = 1; i < route.vertices.size(); ++i) {
    if ((route.vertices[i] - route.vertices[i - 1]).norm() < 1e-6) {
      warnings.push_back(who + "segment " + std::to_string(i - 1) + " (vertices " +
                         std::to_string(i - 1) + "-" + std::to_string(i) +
                         ") has zero length and is ignored");
      ++zero_length;
    }
  }
  const int distinct =
      route.vertices.empty() ? 0 : static_cast<int>(route.vertices.size()) - zero_length;
  if (distinct < 2) {
    warnings.push_back(who + "has " + std::to_string(distinct) +
                       " distinct vertices; at least two are needed to place locations");
  }
  if (!(route.camera_height_m > 0 && route.camera_height_m <= 10)) {
    std::ostringstream out;
    out << who << "camera height " << route.camera_height_m << " m is outside (0, 10] m";
    warnings.push_back(out.str());
  }
  return warnings;
}

Route WithoutZeroLengthSegments(const Route& route, double min_segment_m) {
  CheckRouteFinite(route, "route '" + route.name + "'");
  Route result = route;
  result.vertices.clear();
  for (const Eigen::Vector2d& v : route.vertices) {
    if (!result.vertices.empty() && (v - result.vertices.back()).norm() < min_segment_m) continue;
    result.vertices.push_back(v);
  }
  return result;
}

}  // namespace viewseq
