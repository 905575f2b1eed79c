#include "engine/route/placement.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/core/error.h"
#include "engine/core/options.h"

namespace viewseq {
namespace {

std::string PositionId(int position_index, const char* suffix) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "P%02d%s", position_index, suffix);
  return buffer;
}

Location MakeLocation(const Route& route, const std::string& id, int position_index,
                      const Eigen::Vector2d& position, double heading_rad, double arc_length_m,
                      int segment_index) {
  Location location;
  location.id = id;
  location.position_index = position_index;
  location.position = position;
  location.heading_rad = WrapAngle(heading_rad);
  location.arc_length_m = arc_length_m;
  location.segment_index = segment_index;
  location.world_from_cam = WorldFromCamFromHeading(
      Eigen::Vector3d(position.x(), position.y(), route.camera_height_m), location.heading_rad);
  return location;
}

}  // namespace

void PlacementOptions::Check() const {
  CheckFinite(spacing_m, "spacing_m");
  CheckOption(spacing_m > 0, "spacing_m", "must be positive");
  CheckOption(min_gap_fraction >= 0 && min_gap_fraction < 1, "min_gap_fraction",
              "must be in [0, 1)");
  CheckOption(turn_threshold_deg >= 0 && turn_threshold_deg < 180, "turn_threshold_deg",
              "must be in [0, 180)");
  CheckOption(training_views >= 1 && training_views <= 101, "training_views",
              "must be in [1, 101]");
  CheckFinite(training_spacing_m, "training_spacing_m");
  CheckOption(training_spacing_m >= 0, "training_spacing_m", "must not be negative");
}

std::vector<Location> PlaceLocations(const Route& input_route, const PlacementOptions& options) {
  options.Check();
  const Route route = WithoutZeroLengthSegments(input_route);
  if (!std::isfinite(route.camera_height_m)) {
    throw InputError("route '" + route.name + "': camera_height_m must be finite");
  }
  if (route.vertices.size() < 2) {
    throw InputError("route '" + route.name + "' has " + std::to_string(route.vertices.size()) +
                     " distinct vertices; at least two are needed to place locations");
  }
  const int segment_count = static_cast<int>(route.vertices.size()) - 1;
  std::vector<double> heading(segment_count), length(segment_count);
  for (int i = 0; i < segment_count; ++i) {
    const Eigen::Vector2d d = route.vertices[i + 1] - route.vertices[i];
    heading[i] = std::atan2(d.y(), d.x());
    length[i] = d.norm();
  }
  // Count before placing: the route and the spacing, not memory, decide how many there are.
  double estimate = 2.0 * static_cast<double>(route.vertices.size());
  for (double l : length) estimate += std::floor(l / options.spacing_m);
  if (!(estimate <= static_cast<double>(kMaxLocations))) {
    char why[160];
    std::snprintf(why, sizeof why, " (%.1f m) at a spacing of %g m would get about %.0f locations",
                  route.Length(), options.spacing_m, estimate);
    throw InputError("route '" + route.name + "'" + why + ", more than " +
                     std::to_string(kMaxLocations) + "; use a larger spacing or a shorter route");
  }
  const double turn_threshold = DegToRad(options.turn_threshold_deg);
  const double min_gap = options.min_gap_fraction * options.spacing_m;

  std::vector<Location> locations;
  int position_index = 0;
  double arc = 0;
  for (int i = 0; i < segment_count; ++i) {
    const Eigen::Vector2d& start = route.vertices[i];
    const Eigen::Vector2d dir(std::cos(heading[i]), std::sin(heading[i]));
    // The segment's first vertex.
    if (i > 0 && std::abs(WrapAngle(heading[i] - heading[i - 1])) > turn_threshold) {
      locations.push_back(MakeLocation(route, PositionId(position_index, "a"), position_index,
                                       start, heading[i - 1], arc, i - 1));
      locations.push_back(MakeLocation(route, PositionId(position_index, "b"), position_index,
                                       start, heading[i], arc, i));
    } else {
      locations.push_back(MakeLocation(route, PositionId(position_index, ""), position_index, start,
                                       heading[i], arc, i));
    }
    ++position_index;
    // Regular positions inside the segment.
    for (int k = 1;; ++k) {
      const double along = k * options.spacing_m;
      if (along > length[i] - min_gap + 1e-9 || along >= length[i] - 1e-9) break;
      locations.push_back(MakeLocation(route, PositionId(position_index, ""), position_index,
                                       start + along * dir, heading[i], arc + along, i));
      ++position_index;
    }
    arc += length[i];
  }
  locations.push_back(MakeLocation(route, PositionId(position_index, ""), position_index,
                                   route.vertices.back(), heading.back(), arc, segment_count - 1));
  return locations;
}

std::vector<Rigid3d> TrainingViewpoints(const Route& route, const Location& location,
                                        const PlacementOptions& options) {
  options.Check();
  std::vector<Rigid3d> poses;
  const Eigen::Vector2d dir(std::cos(location.heading_rad), std::sin(location.heading_rad));
  const double centre = 0.5 * (options.training_views - 1);
  for (int k = 0; k < options.training_views; ++k) {
    const Eigen::Vector2d p = location.position + (k - centre) * options.training_spacing_m * dir;
    poses.push_back(WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), route.camera_height_m),
                                            location.heading_rad));
  }
  return poses;
}

nlohmann::json LocationsToJson(const Route& route, const PlacementOptions& options,
                               const std::vector<Location>& locations) {
  nlohmann::json list = nlohmann::json::array();
  for (const Location& l : locations) {
    const Rigid3d& p = l.world_from_cam;
    list.push_back({{"id", l.id},
                    {"position_index", l.position_index},
                    {"position", {l.position.x(), l.position.y()}},
                    {"heading_deg", RadToDeg(l.heading_rad)},
                    {"arc_length_m", l.arc_length_m},
                    {"segment_index", l.segment_index},
                    {"pose",
                     {p.translation.x(), p.translation.y(), p.translation.z(), p.rotation.x(),
                      p.rotation.y(), p.rotation.z(), p.rotation.w()}}});
  }
  return {{"format", "viewseq-locations"},
          {"version", 1},
          {"route", route.name},
          {"camera_height_m", route.camera_height_m},
          {"spacing_m", options.spacing_m},
          {"locations", list}};
}

std::vector<Location> LocationsFromJson(const nlohmann::json& json, const std::string& file_name) {
  auto number = [&](const nlohmann::json& v, const std::string& field) {
    if (!v.is_number()) throw InputError(file_name, 0, field, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw InputError(file_name, 0, field, "must be a finite number");
    return x;
  };
  if (!json.is_object() || !json.contains("locations") || !json["locations"].is_array()) {
    throw InputError(file_name, 0, "locations", "must be an array");
  }
  std::vector<Location> locations;
  const nlohmann::json& list = json["locations"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string f = "locations[" + std::to_string(i) + "]";
    const nlohmann::json& item = list[i];
    if (!item.is_object()) throw InputError(file_name, 0, f, "must be an object");
    for (const char* key : {"id", "position_index", "position", "heading_deg", "pose"}) {
      if (!item.contains(key)) throw InputError(file_name, 0, f + "." + key, "is missing");
    }
    if (!item["id"].is_string()) throw InputError(file_name, 0, f + ".id", "must be a string");
    Location l;
    l.id = item["id"].get<std::string>();
    l.position_index = static_cast<int>(number(item["position_index"], f + ".position_index"));
    if (!item["position"].is_array() || item["position"].size() != 2) {
      throw InputError(file_name, 0, f + ".position", "must be [x, y]");
    }
    l.position = {number(item["position"][0], f + ".position[0]"),
                  number(item["position"][1], f + ".position[1]")};
    l.heading_rad = DegToRad(number(item["heading_deg"], f + ".heading_deg"));
    l.arc_length_m =
        item.contains("arc_length_m") ? number(item["arc_length_m"], f + ".arc_length_m") : 0.0;
    l.segment_index = item.contains("segment_index")
                          ? static_cast<int>(number(item["segment_index"], f + ".segment_index"))
                          : 0;
    const nlohmann::json& pose = item["pose"];
    if (!pose.is_array() || pose.size() != 7) {
      throw InputError(file_name, 0, f + ".pose", "must be [x, y, z, qx, qy, qz, qw]");
    }
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = number(pose[k], f + ".pose[" + std::to_string(k) + "]");
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-9) throw InputError(file_name, 0, f + ".pose", "quaternion is zero");
    l.world_from_cam = Rigid3d(q, Eigen::Vector3d(v[0], v[1], v[2]));
    locations.push_back(l);
  }
  return locations;
}

}  // namespace viewseq
