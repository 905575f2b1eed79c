#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/geometry/rigid3d.h"
#include "engine/route/route.h"

namespace viewseq {

// How locations are placed on a route (the paper's Sec. IV-A and V).
struct PlacementOptions {
  // Distance between consecutive positions along a segment, metres. Positions restart at
  // every turn, so that each turn is a position.
  double spacing_m = 10.0;
  // A final stretch shorter than this fraction of the spacing before the next vertex gets no
  // position of its own (the vertex is the next position).
  double min_gap_fraction = 0.5;
  // A vertex where the heading changes by more than this is a turn: it gets two locations,
  // one facing along the incoming segment ("a") and one along the outgoing segment ("b").
  // Smaller bends get one location facing along the outgoing segment.
  double turn_threshold_deg = 20.0;
  // Training viewpoints per location (the paper's five consecutive views) and their spacing
  // along the location's heading, centred on the location.
  int training_views = 5;
  double training_spacing_m = 0.3;

  // Throws OptionsError naming the field.
  void Check() const;
};

// A location on a route: a viewpoint (position and orientation) for which a localisation SVM
// is learned. Several locations may share a position (the two directions at a turn).
struct Location {
  std::string id;          // stable: "P03" for a plain position, "P04a"/"P04b" at a turn
  int position_index = 0;  // index of the position along the route (0-based)
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // on the ground, map x, y
  double heading_rad = 0;                              // counter-clockwise from +x
  double arc_length_m = 0;                             // along the route from its start
  int segment_index = 0;                               // segment whose direction the location faces
  Rigid3d world_from_cam;  // camera at the route's camera height, level, facing heading
};

// More locations than any route is trained for (the paper's route has twelve); a route and
// spacing that would place more are refused before any is made.
inline constexpr std::size_t kMaxLocations = 10000;

// Places locations along `route` (zero-length segments are dropped first). Throws
// InputError when the route has fewer than two distinct vertices or non-finite numbers or
// when it would get more than kMaxLocations locations (a long route at a tiny spacing),
// OptionsError for bad options. Deterministic: the same route and options give the same ids.
std::vector<Location> PlaceLocations(const Route& route, const PlacementOptions& options);

// The training viewpoints of a location: `options.training_views` camera poses spaced
// `options.training_spacing_m` along the location's heading, centred on it (the middle one
// is the location itself for an odd count), all with the location's orientation.
std::vector<Rigid3d> TrainingViewpoints(const Route& route, const Location& location,
                                        const PlacementOptions& options);

// JSON of a location list (docs/formats.md, "Locations JSON"):
//   {"route": name, "spacing_m": 10, "locations": [{"id": "P00", "position_index": 0,
//    "position": [x, y], "heading_deg": .., "arc_length_m": .., "segment_index": 0,
//    "pose": [x, y, z, qx, qy, qz, qw]}, ...]}
nlohmann::json LocationsToJson(const Route& route, const PlacementOptions& options,
                               const std::vector<Location>& locations);
// Throws InputError naming file and field.
std::vector<Location> LocationsFromJson(const nlohmann::json& json, const std::string& file_name);

}  // namespace viewseq
