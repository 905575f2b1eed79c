#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace viewseq {

// Foliage colour of a season.
enum class Season { kSpring, kSummer, kAutumn, kWinter };

// Conditions of a day: they change the appearance of a render only, never its geometry,
// labels or depth.
struct Condition {
  std::string name = "acquisition";
  // Sun position: azimuth counter-clockwise from +x (east) in the ground plane, elevation
  // above the horizon.
  double sun_azimuth_deg = 135;
  double sun_elevation_deg = 45;
  double sun_strength = 1.0;  // direct light relative to a clear midday sun
  double ambient = 0.45;      // sky light on a surface facing up
  // 0 = clear blue sky with sharp shadows, 1 = fully overcast (grey sky, diffuse light).
  double overcast = 0.0;
  double cloud_cover = 0.35;  // fraction of the sky covered by clouds (clear skies)
  Season season = Season::kSummer;
  double exposure = 1.0;                                     // multiplies the radiance
  Eigen::Vector3d white_balance = Eigen::Vector3d(1, 1, 1);  // gains for r, g, b
  double noise_sigma = 2.0;  // sensor noise, standard deviation in 8-bit levels

  // Unit vector in world coordinates pointing towards the sun.
  Eigen::Vector3d SunDirection() const;
  // Throws OptionsError naming the bad field.
  void Check() const;
};

// Named presets: `acquisition` (clear summer morning), `test-a` (another day: overcast, no
// shadows, different exposure), `test-b` (another season and time of day: autumn foliage, low
// evening sun from the west, warm white balance). Throws InputError for unknown names.
Condition ConditionPreset(const std::string& name);
std::vector<std::string> ConditionPresetNames();

const char* SeasonName(Season season);

nlohmann::json ConditionToJson(const Condition& condition);

}  // namespace viewseq
