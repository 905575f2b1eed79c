#pragma once

#include <cstdint>

#include "engine/world/condition.h"
#include "engine/world/scene.h"

namespace viewseq {

// Procedural textures of the synthetic world: functions of the world position only, so that
// every render of the same scene sees the same surface detail (which the tracker and the
// window features depend on). Colours are albedos in [0, 1].

// A well-spread value in [0, 1) for a lattice point.
double HashUnit(int x, int y, int z, std::uint32_t seed);
// An approximately standard normal value from a 64-bit hash (sum of four uniforms).
double GaussianFromHash(std::uint64_t hash);

// Smooth value noise in [0, 1] on a unit lattice, and fractal sums of octaves (also [0, 1]).
double ValueNoise2(double x, double y, std::uint32_t seed);
double ValueNoise3(double x, double y, double z, std::uint32_t seed);
double Fbm2(double x, double y, std::uint32_t seed, int octaves);
double Fbm3(double x, double y, double z, std::uint32_t seed, int octaves);

// A facade point: `face` 0..3 (-x, +x, -y, +y), `u` metres along the wall of `length`, `z`
// height. Window grid per floor with frames, floor lines, brick or panel wall texture.
Rgb FacadeColor(const SceneBuilding& building, int face, double u, double length, double z);
Rgb RoofColor(const SceneBuilding& building, const Eigen::Vector3d& point);
// Crown colour of a tree at a surface point for a season (noisy foliage).
Rgb FoliageColor(const SceneTree& tree, Season season, const Eigen::Vector3d& point);
// The scene's lawn colour as it looks in a season.
Rgb LawnColor(const Rgb& summer_lawn, Season season);

}  // namespace viewseq
