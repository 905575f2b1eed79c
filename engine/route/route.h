#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {

// A route to be navigated: a named polyline on the ground (z = 0) in map coordinates. The
// camera of every viewpoint on it is `camera_height_m` above the ground.
struct Route {
  std::string name;
  std::vector<Eigen::Vector2d> vertices;  // map x, y in metres, in driving order
  double camera_height_m = 1.2;

  // Total length of the polyline in metres.
  double Length() const;
};

// JSON form (docs/formats.md, "Route JSON"):
//   {"name": "test", "camera_height_m": 1.2, "vertices": [[x, y], [x, y], ...]}
nlohmann::json RouteToJson(const Route& route);
// Throws InputError naming `file_name` and the field (`vertices[3][1]`) for a missing or
// mistyped field or a non-finite number. Fewer than two vertices and zero-length segments are
// accepted here (a route being drawn); ValidateRoute reports them.
Route RouteFromJson(const nlohmann::json& json, const std::string& file_name,
                    const std::string& field_path = "");

// Reads a route file. Throws IoError when it cannot be read, InputError as RouteFromJson.
Route ReadRoute(const std::filesystem::path& path);
// Writes a route file atomically. Throws IoError; InputError for non-finite numbers.
void WriteRoute(const std::filesystem::path& path, const Route& route);

// Problems of a route that do not stop placement but that a person should see: fewer than
// two distinct vertices, zero-length segments (dropped by placement), a camera height outside
// (0, 10] m. Returns one readable message per problem; empty when the route is fine.
std::vector<std::string> ValidateRoute(const Route& route);

// The route without repeated vertices (segments shorter than `min_segment_m`). Throws
// InputError for non-finite coordinates.
Route WithoutZeroLengthSegments(const Route& route, double min_segment_m = 1e-6);

}  // namespace viewseq
