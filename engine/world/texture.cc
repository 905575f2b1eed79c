#include "engine/world/texture.h"

#include <algorithm>
#include <cmath>

namespace viewseq {
namespace {

[[gnu::always_inline]] inline std::uint32_t Hash32(std::uint32_t x, std::uint32_t y,
                                                   std::uint32_t z, std::uint32_t seed) {
  std::uint32_t h = seed * 0x27d4eb2du + x * 0x9e3779b1u;
  h ^= y * 0x85ebca6bu + (h << 6) + (h >> 2);
  h ^= z * 0xc2b2ae35u + (h << 6) + (h >> 2);
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

// HashUnit, inlined into the noise functions (it was a call per lattice corner and most of
// their time); the same integer arithmetic, so the same values.
[[gnu::always_inline]] inline double Unit(int x, int y, int z, std::uint32_t seed) {
  return Hash32(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                static_cast<std::uint32_t>(z), seed) *
         (1.0 / 4294967296.0);
}

double Smooth(double t) { return t * t * (3 - 2 * t); }
double Lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

double HashUnit(int x, int y, int z, std::uint32_t seed) { return Unit(x, y, z, seed); }

double GaussianFromHash(std::uint64_t hash) {
  // The four 16-bit uniforms are added as integers and scaled once: each of them over 65536,
  // and every partial sum, is exact in a double, so this is the same number as adding the
  // four scaled uniforms one by one.
  const std::uint64_t sum16 =
      (hash & 0xffff) + ((hash >> 16) & 0xffff) + ((hash >> 32) & 0xffff) + ((hash >> 48) & 0xffff);
  const double sum = static_cast<double>(sum16) / 65536.0;
  // The sum of four uniforms has mean 2 and variance 4 / 12.
  return (sum - 2.0) * 1.7320508075688772;
}

double ValueNoise2(double x, double y, std::uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const double tx = Smooth(x - fx), ty = Smooth(y - fy);
  const double a = Unit(ix, iy, 0, seed), b = Unit(ix + 1, iy, 0, seed);
  const double c = Unit(ix, iy + 1, 0, seed), d = Unit(ix + 1, iy + 1, 0, seed);
  return Lerp(Lerp(a, b, tx), Lerp(c, d, tx), ty);
}

double ValueNoise3(double x, double y, double z, std::uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  const double tx = Smooth(x - fx), ty = Smooth(y - fy), tz = Smooth(z - fz);
  double layer[2];
  for (int k = 0; k < 2; ++k) {
    const double a = Unit(ix, iy, iz + k, seed), b = Unit(ix + 1, iy, iz + k, seed);
    const double c = Unit(ix, iy + 1, iz + k, seed);
    const double d = Unit(ix + 1, iy + 1, iz + k, seed);
    layer[k] = Lerp(Lerp(a, b, tx), Lerp(c, d, tx), ty);
  }
  return Lerp(layer[0], layer[1], tz);
}

double Fbm2(double x, double y, std::uint32_t seed, int octaves) {
  double sum = 0, amplitude = 0.5, total = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * ValueNoise2(x, y, seed + static_cast<std::uint32_t>(o) * 131u);
    total += amplitude;
    x = x * 2.03 + 17.1;
    y = y * 2.03 - 5.3;
    amplitude *= 0.5;
  }
  return sum / total;
}

double Fbm3(double x, double y, double z, std::uint32_t seed, int octaves) {
  double sum = 0, amplitude = 0.5, total = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * ValueNoise3(x, y, z, seed + static_cast<std::uint32_t>(o) * 131u);
    total += amplitude;
    x = x * 2.03 + 17.1;
    y = y * 2.03 - 5.3;
    z = z * 2.03 + 3.7;
    amplitude *= 0.5;
  }
  return sum / total;
}

Rgb FacadeColor(const SceneBuilding& b, int face, double u, double length, double z) {
  const std::uint32_t seed = static_cast<std::uint32_t>(b.texture_seed);
  // Window grid: whole periods centred on the wall, margins at the corners, floors that fit
  // under the roof with a parapet.
  const double spacing = b.window_spacing_m, floor_h = b.floor_height_m;
  const int columns = static_cast<int>(std::floor((length - 1.2) / spacing));
  const int floors = static_cast<int>(std::floor((b.height_m - 0.6) / floor_h));
  const int floor = static_cast<int>(std::floor(z / floor_h));
  const double fv = z - floor * floor_h;
  if (floor >= 0 && floor < floors && columns > 0) {
    const double u0 = 0.5 * (length - columns * spacing);
    const int column = static_cast<int>(std::floor((u - u0) / spacing));
    if (column >= 0 && column < columns) {
      const double fu = u - u0 - column * spacing;
      const double left = 0.5 * (spacing - b.window_width_m);
      const double sill = 0.55 * (floor_h - b.window_height_m);
      if (fu >= left && fu <= left + b.window_width_m && fv >= sill &&
          fv <= sill + b.window_height_m) {
        constexpr double kFrame = 0.08;
        const double du = std::min(fu - left, left + b.window_width_m - fu);
        const double dv = std::min(fv - sill, sill + b.window_height_m - fv);
        if (du < kFrame || dv < kFrame) return Rgb(0.78, 0.78, 0.76);
        // Mullion in the middle of wide windows.
        if (b.window_width_m > 1.3 && std::abs(fu - left - 0.5 * b.window_width_m) < 0.04) {
          return Rgb(0.7, 0.7, 0.68);
        }
        const double pane = HashUnit(column, floor, face, seed);
        if (pane < 0.12) return Rgb(0.75, 0.68, 0.52) * (0.8 + 0.3 * pane / 0.12);  // curtains
        // Glass: darker at the bottom, a little sky reflected at the top.
        const double reflect = (fv - sill) / b.window_height_m;
        return b.window_color * (0.7 + 0.6 * pane) + Rgb(0.10, 0.12, 0.16) * reflect;
      }
    }
  }
  Rgb wall = b.wall_color;
  // Floor line: a slab band at every floor level.
  if (fv < 0.22 && floor > 0) return wall * 0.72;
  if (seed % 2 == 0) {
    // Brick: staggered courses with mortar joints and per-brick variation.
    const double course_h = 0.5 * b.brick_scale_m, brick_l = b.brick_scale_m;
    const int course = static_cast<int>(std::floor(z / course_h));
    const double shifted = u / brick_l + (course % 2) * 0.5;
    const int brick = static_cast<int>(std::floor(shifted));
    const double bu = shifted - brick, bv = z / course_h - course;
    if (bu < 0.06 || bv < 0.1) return wall * 0.78 + Rgb(0.1, 0.1, 0.1);
    return wall * (0.82 + 0.3 * HashUnit(brick, course, face, seed));
  }
  // Render or panels: large-scale stains and fine grain.
  const double n = Fbm2(u / b.brick_scale_m * 0.25, z / b.brick_scale_m * 0.25, seed, 2);
  const double grain = ValueNoise2(u * 12.0, z * 12.0, seed + 5);
  return wall * ((0.82 + 0.3 * n) * (0.9 + 0.2 * grain));
}

Rgb RoofColor(const SceneBuilding& b, const Eigen::Vector3d& p) {
  const double n =
      ValueNoise2(p.x() * 2.0, p.y() * 2.0, static_cast<std::uint32_t>(b.texture_seed));
  return b.roof_color * (0.8 + 0.4 * n);
}

Rgb FoliageColor(const SceneTree& t, Season season, const Eigen::Vector3d& p) {
  Rgb base(0.16, 0.34, 0.10);
  switch (season) {
    case Season::kSpring:
      base = Rgb(0.34, 0.52, 0.18);
      break;
    case Season::kSummer:
      base = Rgb(0.16, 0.34, 0.10);
      break;
    case Season::kAutumn:
      base = Rgb(0.58, 0.34, 0.09);
      break;
    case Season::kWinter:
      base = Rgb(0.32, 0.27, 0.20);
      break;
  }
  const double tint = t.foliage_tint;
  base = Rgb(base.x() * (1 + 0.15 * tint), base.y() * (1 - 0.05 * tint), base.z()).cwiseMin(1.0);
  const std::uint32_t seed = static_cast<std::uint32_t>(t.texture_seed);
  // Clumps of leaves (about 0.5 m) and single leaves (about 0.1 m), strongly contrasted.
  const double clumps = ValueNoise3(p.x() * 2.0, p.y() * 2.0, p.z() * 2.0, seed);
  const double leaves = ValueNoise3(p.x() * 9.0, p.y() * 9.0, p.z() * 9.0, seed + 3);
  return base * ((0.45 + 0.8 * clumps) * (0.6 + 0.7 * leaves));
}

Rgb LawnColor(const Rgb& lawn, Season season) {
  switch (season) {
    case Season::kSpring:
      return Rgb(lawn.x() * 1.1, lawn.y() * 1.1, lawn.z());
    case Season::kSummer:
      return lawn;
    case Season::kAutumn:
      return Rgb(lawn.x() * 1.45, lawn.y() * 1.0, lawn.z() * 0.9);
    case Season::kWinter:
      return Rgb(lawn.x() * 1.5, lawn.y() * 0.9, lawn.z() * 1.1);
  }
  return lawn;
}

}  // namespace viewseq
