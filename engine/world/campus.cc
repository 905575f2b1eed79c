// The built-in campus. The layout follows the paper's figures: an L-shaped acquisition road
// with two long wall-like buildings along it (Fig. 5), and an open square south-west of the
// road, crossed by the test route with two turns (Fig. 7).
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "engine/core/rng.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

struct Footprint {
  const char* name;
  double x0, y0, x1, y1, height_m;
};

// Fixed footprints: the acquisition road runs along y = 40 (x -50..30) and x = 30
// (y 40..-30); the open square spans x -46..22, y -14..31.
constexpr std::array<Footprint, 11> kBuildings = {{
    {"north-wall", -52, 46, 24, 56, 14},  // long building along the first leg
    {"east-wall", 36, -34, 47, 34, 18},   // long building along the second leg
    {"west-hall", -72, -20, -56, 18, 10},
    {"library", -70, -66, -42, -46, 22},
    {"south-lab", -32, -62, 4, -40, 12},
    {"tower", 10, -62, 22, -46, 25},
    {"gym", 40, 46, 70, 70, 9},
    {"north-annex", -72, 62, -40, 74, 20},
    {"east-lab", 54, -22, 72, 20, 11},
    {"kiosk", -72, 26, -62, 35, 8},
    {"south-east-hall", 40, -70, 70, -50, 13},
}};

constexpr std::array<std::array<double, 3>, 6> kWallPalette = {{
    {0.72, 0.66, 0.56},  // sandstone
    {0.62, 0.62, 0.60},  // concrete
    {0.55, 0.30, 0.22},  // red brick
    {0.82, 0.80, 0.74},  // white render
    {0.76, 0.68, 0.44},  // ochre
    {0.45, 0.47, 0.52},  // blue-grey panels
}};

double Uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

bool InsideFootprint(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                     double margin) {
  return p.x() > lo.x() - margin && p.x() < hi.x() + margin && p.y() > lo.y() - margin &&
         p.y() < hi.y() + margin;
}

// The buildings of kBuildings, their colours and facade measures drawn from rng.
void AddBuildings(std::uint64_t seed, Rng& rng, Scene* scene) {
  for (std::size_t i = 0; i < kBuildings.size(); ++i) {
    const Footprint& f = kBuildings[i];
    SceneBuilding b;
    b.name = f.name;
    b.min_xy = {f.x0, f.y0};
    b.max_xy = {f.x1, f.y1};
    b.height_m = f.height_m;
    const auto& base = kWallPalette[(i + seed) % kWallPalette.size()];
    for (int c = 0; c < 3; ++c) {
      b.wall_color[c] =
          std::clamp(base[static_cast<std::size_t>(c)] + Uniform(rng, -0.04, 0.04), 0.0, 1.0);
    }
    b.window_color = Rgb(0.10 + Uniform(rng, 0, 0.06), 0.14 + Uniform(rng, 0, 0.06),
                         0.20 + Uniform(rng, 0, 0.1));
    b.roof_color = Rgb::Constant(0.30 + Uniform(rng, 0, 0.1));
    b.floor_height_m = Uniform(rng, 3.2, 4.0);
    b.window_spacing_m = Uniform(rng, 2.4, 3.6);
    b.window_width_m = b.window_spacing_m * Uniform(rng, 0.4, 0.65);
    b.window_height_m = b.floor_height_m * Uniform(rng, 0.4, 0.55);
    b.brick_scale_m = Uniform(rng, 0.2, 0.4);
    b.texture_seed = HashMix(seed, 1000 + i);
    scene->buildings.push_back(b);
  }
}

void AddGround(Scene* scene) {
  // Ground: the L-shaped road with a centre line, a road from the corner to the east, the
  // paved square, gravel footpaths from the road into the square.
  scene->ground_strips.push_back({GroundKind::kAsphalt, {{-75, 40}, {30, 40}, {30, -75}}, 7, true});
  scene->ground_strips.push_back({GroundKind::kAsphalt, {{30, 40}, {30, 75}}, 7, true});
  scene->ground_strips.push_back({GroundKind::kGravel, {{-25, 37}, {-25, 31}}, 3, false});
  scene->ground_strips.push_back({GroundKind::kGravel, {{27, 10}, {22, 10}}, 3, false});
  scene->ground_strips.push_back({GroundKind::kGravel, {{-14, -14}, {-14, -38}}, 2.5, false});
  scene->ground_strips.push_back({GroundKind::kGravel, {{-46, 0}, {-56, 0}}, 2.5, false});
  scene->ground_areas.push_back({GroundKind::kPaving, {-46, -14}, {22, 31}, 1.2});
  scene->ground_areas.push_back({GroundKind::kAsphalt, {-60, 42}, {26, 45}, 1});
}

void AddTrees(std::uint64_t seed, Rng& rng, Scene* scene) {
  // Trees: rows along the road, groups in front of the southern and western buildings, a few
  // at the edges of the square and east of the road. Jittered by the seed, kept off the
  // routes (the camera passes under no crown) and out of buildings.
  std::vector<Eigen::Vector2d> spots;
  for (int k = 0; k < 9; ++k) spots.push_back({-46 + 8.0 * k, 34});  // south of the first leg
  for (int k = 0; k < 7; ++k) spots.push_back({24, -26 + 8.0 * k});  // west of the second leg
  for (int k = 0; k < 10; ++k) {                                     // before the south lab
    spots.push_back({Uniform(rng, -40, 8), Uniform(rng, -36, -18)});
  }
  for (int k = 0; k < 6; ++k) spots.push_back({Uniform(rng, -54, -49), Uniform(rng, -16, 22)});
  const std::array<Eigen::Vector2d, 6> square_edges = {
      {{-44, 29}, {-44, -12}, {-28, -12}, {8, 29}, {20, 29}, {20, -12}}};
  for (const auto& p : square_edges) spots.push_back(p);
  for (int k = 0; k < 6; ++k) spots.push_back({Uniform(rng, 50, 72), Uniform(rng, 24, 42)});
  for (int k = 0; k < 4; ++k) spots.push_back({Uniform(rng, -38, 20), Uniform(rng, 60, 72)});
  for (std::size_t i = 0; i < spots.size(); ++i) {
    Eigen::Vector2d p = spots[i] + Eigen::Vector2d(Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    SceneTree t;
    const double crown_r = Uniform(rng, 1.8, 3.2);
    // Keep the crown off the routes and roads' centre and the trunk out of buildings.
    bool ok = true;
    for (const auto& [name, line] : scene->routes)
      ok &= DistanceToPolyline(p, line) > crown_r + 1.0;
    for (const auto& b : scene->buildings) ok &= !InsideFootprint(p, b.min_xy, b.max_xy, crown_r);
    if (!ok) continue;
    t.trunk_xy = p;
    t.trunk_radius_m = Uniform(rng, 0.15, 0.3);
    const double crown_base = Uniform(rng, 2.4, 3.5);
    const double crown_h = Uniform(rng, 2.0, 3.5);
    t.crown_radii = {crown_r * Uniform(rng, 0.9, 1.1), crown_r * Uniform(rng, 0.9, 1.1), crown_h};
    t.crown_center = {p.x(), p.y(), crown_base + crown_h};
    t.trunk_height_m = crown_base + 0.5 * crown_h;
    t.foliage_tint = Uniform(rng, -1, 1);
    t.texture_seed = HashMix(seed, 5000 + i);
    scene->trees.push_back(t);
  }
}

void AddProps(Scene* scene) {
  // Props: lamp poles along the road, benches at the square, hedges before the buildings.
  for (int k = 0; k < 6; ++k) {
    scene->props.push_back({PropKind::kPole,
                            {-44 + 15.0 * k, 36.6},
                            {-44 + 15.0 * k, 36.6},
                            0.09,
                            5.5,
                            Rgb(0.35, 0.36, 0.38)});
  }
  for (int k = 0; k < 5; ++k) {
    scene->props.push_back({PropKind::kPole,
                            {26.6, 30 - 14.0 * k},
                            {26.6, 30 - 14.0 * k},
                            0.09,
                            5.5,
                            Rgb(0.35, 0.36, 0.38)});
  }
  for (int k = 0; k < 6; ++k) {
    const double x = -38 + 11.0 * k;
    scene->props.push_back(
        {PropKind::kBench, {x, 29.6}, {x + 1.8, 30.2}, 0.0, 0.48, Rgb(0.42, 0.28, 0.16)});
    scene->props.push_back(
        {PropKind::kBench, {x, -12.6}, {x + 1.8, -12.0}, 0.0, 0.48, Rgb(0.42, 0.28, 0.16)});
  }
  for (int k = 0; k < 5; ++k) {
    const double x = -48 + 14.5 * k;
    scene->props.push_back(
        {PropKind::kHedge, {x, 44.0}, {x + 9, 45.0}, 0.0, 1.1, Rgb(0.14, 0.26, 0.10)});
  }
  scene->props.push_back(
      {PropKind::kHedge, {33.6, -28}, {34.4, 30}, 0.0, 0.9, Rgb(0.14, 0.26, 0.10)});
  scene->props.push_back(
      {PropKind::kHedge, {-30, -38.6}, {2, -37.8}, 0.0, 1.0, Rgb(0.15, 0.27, 0.11)});
  scene->props.push_back(
      {PropKind::kHedge, {-55.4, -18}, {-54.6, 16}, 0.0, 1.0, Rgb(0.15, 0.27, 0.11)});
}

}  // namespace

Scene BuildCampusScene(std::uint64_t seed) {
  Scene scene;
  scene.name = "campus";
  scene.seed = seed;
  scene.min_xy = {-75, -75};
  scene.max_xy = {75, 75};
  Rng rng = MakeRng(seed, 0xca3905);
  scene.lawn_color = Rgb(0.28 + Uniform(rng, -0.02, 0.02), 0.42, 0.16);
  scene.sky.cloud_seed = HashMix(seed, 77);

  scene.routes["acquisition"] = {{-50, 40}, {30, 40}, {30, -30}};
  scene.routes["test"] = {{-40, 25}, {-10, 25}, {-10, -5}, {20, -5}};

  AddBuildings(seed, rng, &scene);
  AddGround(&scene);
  AddTrees(seed, rng, &scene);
  AddProps(&scene);
  return scene;
}

}  // namespace viewseq
