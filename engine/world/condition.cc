#include "engine/world/condition.h"

#include <cmath>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {

Eigen::Vector3d Condition::SunDirection() const {
  const double az = DegToRad(sun_azimuth_deg), el = DegToRad(sun_elevation_deg);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

void Condition::Check() const {
  CheckFinite(sun_azimuth_deg, "sun_azimuth_deg");
  CheckOption(sun_elevation_deg >= 0 && sun_elevation_deg <= 90, "sun_elevation_deg",
              "must be in [0, 90]");
  CheckOption(sun_strength >= 0 && sun_strength <= 10, "sun_strength", "must be in [0, 10]");
  CheckOption(ambient >= 0 && ambient <= 10, "ambient", "must be in [0, 10]");
  CheckOption(overcast >= 0 && overcast <= 1, "overcast", "must be in [0, 1]");
  CheckOption(cloud_cover >= 0 && cloud_cover <= 1, "cloud_cover", "must be in [0, 1]");
  CheckOption(exposure > 0 && exposure <= 100, "exposure", "must be in (0, 100]");
  CheckOption(white_balance.minCoeff() > 0 && white_balance.maxCoeff() <= 10, "white_balance",
              "gains must be in (0, 10]");
  CheckOption(noise_sigma >= 0 && noise_sigma <= 50, "noise_sigma", "must be in [0, 50]");
}

std::vector<std::string> ConditionPresetNames() { return {"acquisition", "test-a", "test-b"}; }

Condition ConditionPreset(const std::string& name) {
  Condition c;
  c.name = name;
  if (name == "acquisition") {
    // A clear summer morning, sun in the south-east.
    c.sun_azimuth_deg = -40;
    c.sun_elevation_deg = 42;
    c.sun_strength = 1.0;
    c.ambient = 0.55;
    c.overcast = 0.0;
    c.cloud_cover = 0.3;
    c.season = Season::kSummer;
    c.exposure = 1.0;
    c.white_balance = {1.0, 1.0, 1.0};
    c.noise_sigma = 2.0;
    return c;
  }
  if (name == "test-a") {
    // Another day: overcast, diffuse light without shadows, a cooler and brighter exposure.
    c.sun_azimuth_deg = 10;
    c.sun_elevation_deg = 50;
    c.sun_strength = 0.12;
    c.ambient = 0.95;
    c.overcast = 0.9;
    c.cloud_cover = 1.0;
    c.season = Season::kSummer;
    c.exposure = 1.1;
    c.white_balance = {0.94, 1.0, 1.08};
    c.noise_sigma = 3.0;
    return c;
  }
  if (name == "test-b") {
    // Another season and time of day: autumn foliage, low evening sun from the west-south-west,
    // warm white balance.
    c.sun_azimuth_deg = 200;
    c.sun_elevation_deg = 16;
    c.sun_strength = 0.95;
    c.ambient = 0.42;
    c.overcast = 0.1;
    c.cloud_cover = 0.45;
    c.season = Season::kAutumn;
    c.exposure = 1.05;
    c.white_balance = {1.12, 1.0, 0.84};
    c.noise_sigma = 2.5;
    return c;
  }
  std::string names;
  for (const auto& n : ConditionPresetNames()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("unknown condition '" + name + "' (presets: " + names + ")");
}

const char* SeasonName(Season season) {
  switch (season) {
    case Season::kSpring:
      return "spring";
    case Season::kSummer:
      return "summer";
    case Season::kAutumn:
      return "autumn";
    case Season::kWinter:
      return "winter";
  }
  return "summer";
}

nlohmann::json ConditionToJson(const Condition& c) {
  return {{"name", c.name},
          {"sun_azimuth_deg", c.sun_azimuth_deg},
          {"sun_elevation_deg", c.sun_elevation_deg},
          {"sun_strength", c.sun_strength},
          {"ambient", c.ambient},
          {"overcast", c.overcast},
          {"cloud_cover", c.cloud_cover},
          {"season", SeasonName(c.season)},
          {"exposure", c.exposure},
          {"white_balance", {c.white_balance.x(), c.white_balance.y(), c.white_balance.z()}},
          {"noise_sigma", c.noise_sigma}};
}

}  // namespace viewseq
