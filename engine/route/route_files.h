#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/route/route.h"

namespace viewseq {

// A route as a routes file or a project stores it: the engine's route and the fields the
// studio edits with it (docs/formats.md, "Studio route fields and route CSV"), which the
// rest of the engine ignores.
struct StoredRoute {
  int id = 0;               // stable within a project; [0, kMaxStoredRouteId]
  Route route;              // name, vertices, camera height
  double spacing_m = 10.0;  // distance between locations, > 0
  bool visible = true;
  bool editable = true;  // false for a world's reference route
};

// The largest route id a file may give (ids are counted up from it, so INT_MAX would
// overflow).
inline constexpr int kMaxStoredRouteId = 1000000000;

// One route object (route JSON + the fields above) and a list {"routes": [..]}. Throw
// InputError for non-finite numbers.
nlohmann::json StoredRouteToJson(const StoredRoute& route);
nlohmann::json StoredRoutesToJson(const std::vector<StoredRoute>& routes);

// One route object; `where` is its field path in `source` ("routes[2]"); a route without an
// id gets `fallback_id`, one without a name "route <id>". Throws InputError naming `source`
// and the field.
StoredRoute StoredRouteFromJson(const nlohmann::json& item, const std::string& source,
                                const std::string& where, int fallback_id);
// Accepts {"routes": [..]}, a bare array, or a single route object. Routes without an id are
// numbered after the previous one. Throws InputError (file `source`, field).
std::vector<StoredRoute> StoredRoutesFromJson(const nlohmann::json& json,
                                              const std::string& source);

// Routes files: JSON ({"routes": [..]} written; StoredRoutesFromJson's forms read) and a CSV
// of vertices (`route,x,y` header, one row per vertex in driving order; consecutive rows with
// the same name form one route). Readers throw IoError when the file cannot be read and
// InputError naming file, line and field; writers are atomic (IoError) and the CSV writer
// writes commas in names as spaces.
std::vector<StoredRoute> ReadStoredRoutesJson(const std::filesystem::path& path);
void WriteStoredRoutesJson(const std::filesystem::path& path,
                           const std::vector<StoredRoute>& routes);
std::vector<StoredRoute> ReadStoredRoutesCsv(const std::filesystem::path& path);
void WriteStoredRoutesCsv(const std::filesystem::path& path,
                          const std::vector<StoredRoute>& routes);

}  // namespace viewseq
