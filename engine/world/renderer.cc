#include "engine/world/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/world/shadow_reach.h"
#include "engine/world/skyline.h"
#include "engine/world/texture.h"

namespace viewseq {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEpsilon = 1e-6;
constexpr double kGridCell = 2.0;      // metres, edge of a ground-grid cell
constexpr double kGroundRaster = 0.1;  // metres, resolution of the ground material raster

enum class PrimType : std::uint8_t { kBox, kCylinder, kEllipsoid };
enum class Material : std::uint8_t { kFacade, kTrunk, kCrown, kPole, kBench, kHedge };

// One solid of the scene, in the form the ray caster tests.
struct Prim {
  PrimType type = PrimType::kBox;
  Material material = Material::kFacade;
  ObjectClass label = ObjectClass::kBuilding;
  int owner = 0;                                 // index into buildings / trees / props
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();  // bounding box
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();     // cylinder (x, y) / ellipsoid centre
  Eigen::Vector3d inv_radii = Eigen::Vector3d::Ones();  // ellipsoid
  double radius = 0;                                    // cylinder
};

// Ground surfaces of the material raster; id 0 is the lawn.
struct Surface {
  GroundKind kind = GroundKind::kAsphalt;
  double tile_m = 1;
  bool marking = false;
};

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d dir;      // unit
  Eigen::Vector3d inv_dir;  // 1 / dir (inf for zero components)
};

Ray MakeRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  Ray ray{origin, dir, {}};
  for (int i = 0; i < 3; ++i) ray.inv_dir[i] = dir[i] != 0 ? 1.0 / dir[i] : kInf;
  return ray;
}

// Slab test; returns the entry distance (or the exit distance when the origin is inside).
bool IntersectBox(const Ray& ray, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                  double t_max, double* t_hit, int* axis_hit) {
  double t0 = kEpsilon, t1 = t_max;
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    double a = (lo[i] - ray.origin[i]) * ray.inv_dir[i];
    double b = (hi[i] - ray.origin[i]) * ray.inv_dir[i];
    if (std::isnan(a) || std::isnan(b)) {
      // Ray parallel to the slab and starting on its plane: treat as inside.
      if (ray.origin[i] < lo[i] || ray.origin[i] > hi[i]) return false;
      continue;
    }
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = i;
    }
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;  // origin inside the box: not a surface seen from outside
  *t_hit = t0;
  *axis_hit = axis;
  return true;
}

bool IntersectCylinder(const Ray& ray, const Prim& p, double t_max, double* t_hit, int* part) {
  const double ox = ray.origin.x() - p.center.x(), oy = ray.origin.y() - p.center.y();
  const double dx = ray.dir.x(), dy = ray.dir.y();
  const double a = dx * dx + dy * dy;
  const double c = ox * ox + oy * oy - p.radius * p.radius;
  double best = t_max;
  bool found = false;
  if (a > 1e-14) {
    const double b = ox * dx + oy * dy;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > kEpsilon && t < best) {
        const double z = ray.origin.z() + t * ray.dir.z();
        if (z >= p.lo.z() && z <= p.hi.z()) {
          best = t;
          *part = 0;
          found = true;
        }
      }
    }
  }
  if (ray.dir.z() < 0) {  // top cap
    const double t = (p.hi.z() - ray.origin.z()) / ray.dir.z();
    if (t > kEpsilon && t < best) {
      const double x = ox + t * dx, y = oy + t * dy;
      if (x * x + y * y <= p.radius * p.radius) {
        best = t;
        *part = 1;
        found = true;
      }
    }
  }
  if (found) *t_hit = best;
  return found;
}

bool IntersectEllipsoid(const Ray& ray, const Prim& p, double t_max, double* t_hit) {
  const Eigen::Vector3d o = (ray.origin - p.center).cwiseProduct(p.inv_radii);
  const Eigen::Vector3d d = ray.dir.cwiseProduct(p.inv_radii);
  const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0) return false;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t <= kEpsilon || t >= t_max) return false;
  *t_hit = t;
  return true;
}

double Clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// What one render needs of its condition, computed once instead of per ray.
struct Lighting {
  const Condition* condition = nullptr;
  Eigen::Vector3d sun = Eigen::Vector3d::UnitZ();
  Rgb sun_color = Rgb::Ones();
  Rgb sky_light = Rgb::Ones();
  Rgb horizon = Rgb::Ones();
  Rgb zenith = Rgb::Ones();
  bool shadows = true;
  double max_distance = 2000;
  // Per ground-grid cell, the highest top a shadow ray from there can meet (ShadowReachTops);
  // null when the render casts no shadow rays or the sun is too low for it.
  const std::vector<double>* shadow_reach = nullptr;
};

Lighting MakeLighting(const Condition& c, const RenderOptions& options) {
  Lighting l;
  l.condition = &c;
  l.sun = c.SunDirection();
  // Warm direct light at low sun.
  const double warm = Clamp01(1.0 - c.sun_elevation_deg / 30.0);
  l.sun_color = Rgb(1.0, 1.0 - 0.08 * warm, 1.0 - 0.25 * warm);
  l.sky_light = Rgb(0.95, 0.98, 1.05);
  l.horizon = Rgb(0.72, 0.80, 0.92) * (1 - c.overcast) + Rgb(0.78, 0.79, 0.80) * c.overcast;
  l.zenith = Rgb(0.22, 0.42, 0.82) * (1 - c.overcast) + Rgb(0.66, 0.67, 0.69) * c.overcast;
  l.shadows = options.shadows;
  l.max_distance = options.max_distance_m;
  return l;
}

}  // namespace

void RenderOptions::Check() const {
  CheckOption(supersample == 1 || supersample == 2, "supersample", "must be 1 or 2");
  CheckOption(threads >= 0, "threads", "must be >= 0");
  CheckOption(max_distance_m > 0 && std::isfinite(max_distance_m), "max_distance_m",
              "must be positive and finite");
}

struct Renderer::Impl {
  Scene scene;
  std::vector<Prim> prims;
  double max_height = 0;
  // Uniform grid on the ground plane: cell (i, j) lists prims whose bounding box overlaps it.
  Eigen::Vector2d grid_origin = Eigen::Vector2d::Zero();
  int grid_nx = 0, grid_ny = 0;
  std::vector<int> cell_start;  // grid_nx * grid_ny + 1 offsets into cell_prims
  std::vector<int> cell_prims;
  std::vector<double> cell_tops;  // per cell, the highest top of the prims it lists
  // ShadowReachTops per sun direction, made on first use (Render is called from many threads).
  mutable std::mutex shadow_reach_mutex;
  mutable std::vector<std::pair<Eigen::Vector3d, std::shared_ptr<const std::vector<double>>>>
      shadow_reach_cache;
  // Ground material raster over the scene extent (0 = lawn, else index + 1 into surfaces).
  std::vector<Surface> surfaces;
  std::vector<std::uint8_t> ground;
  int ground_nx = 0, ground_ny = 0;

  explicit Impl(const Scene& s);
  void BuildPrims();
  void BuildGrid();
  void BuildGround();

  // Nearest prim hit before t_max; returns the prim index or -1. With `any_hit` it returns
  // the first prim found to be hit before t_max instead (all an occlusion query needs).
  int Trace(const Ray& ray, double t_max, double* t_hit, int* detail, bool any_hit = false) const;
  // True when anything blocks the ray before t_max (shadow rays). `reach` (optional, for rays
  // along the sun direction it was made for) stops the walk where the ray is above
  // everything it can still meet; the answer is the same.
  bool Occluded(const Ray& ray, double t_max, const std::vector<double>* reach = nullptr) const;
  std::shared_ptr<const std::vector<double>> ShadowReach(const Eigen::Vector3d& sun) const;
  // `skyline` (optional, made at the ray's origin) answers rising rays that pass above
  // everything without walking the grid; the answer is the same.
  RayHit Cast(const Ray& ray, double max_distance, int* prim_index, int* detail,
              const Skyline* skyline = nullptr) const;

  int GroundSurfaceAt(double x, double y) const;
  Rgb ShadeGround(const Eigen::Vector3d& p, const Condition& c) const;
  Rgb ShadePrim(const Prim& prim, int detail, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                const Condition& c) const;
  Rgb Sky(const Eigen::Vector3d& dir, const Lighting& l) const;
  Rgb Light(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Lighting& l) const;
  // Radiance along one ray and what it hit.
  Rgb Radiance(const Ray& ray, const Lighting& l, const Skyline* skyline, ObjectClass* label,
               float* depth) const;
  // The skyline of the prims seen from `origin` (for the primary rays of one render).
  Skyline SkylineAt(const Eigen::Vector3d& origin) const;
};

Renderer::Impl::Impl(const Scene& s) : scene(s) {
  BuildPrims();
  BuildGrid();
  BuildGround();
}

void Renderer::Impl::BuildPrims() {
  for (std::size_t i = 0; i < scene.buildings.size(); ++i) {
    const SceneBuilding& b = scene.buildings[i];
    Prim p;
    p.type = PrimType::kBox;
    p.material = Material::kFacade;
    p.label = ObjectClass::kBuilding;
    p.owner = static_cast<int>(i);
    p.lo = {b.min_xy.x(), b.min_xy.y(), 0};
    p.hi = {b.max_xy.x(), b.max_xy.y(), b.height_m};
    prims.push_back(p);
  }
  for (std::size_t i = 0; i < scene.trees.size(); ++i) {
    const SceneTree& t = scene.trees[i];
    Prim trunk;
    trunk.type = PrimType::kCylinder;
    trunk.material = Material::kTrunk;
    trunk.label = ObjectClass::kTree;
    trunk.owner = static_cast<int>(i);
    trunk.center = {t.trunk_xy.x(), t.trunk_xy.y(), 0};
    trunk.radius = t.trunk_radius_m;
    trunk.lo = {t.trunk_xy.x() - t.trunk_radius_m, t.trunk_xy.y() - t.trunk_radius_m, 0};
    trunk.hi = {t.trunk_xy.x() + t.trunk_radius_m, t.trunk_xy.y() + t.trunk_radius_m,
                t.trunk_height_m};
    prims.push_back(trunk);
    Prim crown;
    crown.type = PrimType::kEllipsoid;
    crown.material = Material::kCrown;
    crown.label = ObjectClass::kTree;
    crown.owner = static_cast<int>(i);
    crown.center = t.crown_center;
    crown.inv_radii = t.crown_radii.cwiseInverse();
    crown.lo = t.crown_center - t.crown_radii;
    crown.hi = t.crown_center + t.crown_radii;
    prims.push_back(crown);
  }
  for (std::size_t i = 0; i < scene.props.size(); ++i) {
    const SceneProp& sp = scene.props[i];
    Prim p;
    p.label = ObjectClass::kOther;
    p.owner = static_cast<int>(i);
    if (sp.kind == PropKind::kPole) {
      p.type = PrimType::kCylinder;
      p.material = Material::kPole;
      p.center = {sp.min_xy.x(), sp.min_xy.y(), 0};
      p.radius = sp.radius_m;
      p.lo = {sp.min_xy.x() - sp.radius_m, sp.min_xy.y() - sp.radius_m, 0};
      p.hi = {sp.min_xy.x() + sp.radius_m, sp.min_xy.y() + sp.radius_m, sp.height_m};
    } else {
      p.type = PrimType::kBox;
      p.material = sp.kind == PropKind::kBench ? Material::kBench : Material::kHedge;
      p.lo = {sp.min_xy.x(), sp.min_xy.y(), 0};
      p.hi = {sp.max_xy.x(), sp.max_xy.y(), sp.height_m};
    }
    prims.push_back(p);
  }
  for (const Prim& p : prims) max_height = std::max(max_height, p.hi.z());
  max_height += 0.01;
}

void Renderer::Impl::BuildGrid() {
  Eigen::Vector2d lo = scene.min_xy, hi = scene.max_xy;
  for (const Prim& p : prims) {
    lo = lo.cwiseMin(p.lo.head<2>());
    hi = hi.cwiseMax(p.hi.head<2>());
  }
  grid_origin = lo - Eigen::Vector2d::Constant(kGridCell);
  grid_nx = static_cast<int>(std::ceil((hi.x() - grid_origin.x()) / kGridCell)) + 1;
  grid_ny = static_cast<int>(std::ceil((hi.y() - grid_origin.y()) / kGridCell)) + 1;
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(grid_nx) * grid_ny);
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const Prim& p = prims[k];
    const int i0 = static_cast<int>(std::floor((p.lo.x() - grid_origin.x()) / kGridCell));
    const int i1 = static_cast<int>(std::floor((p.hi.x() - grid_origin.x()) / kGridCell));
    const int j0 = static_cast<int>(std::floor((p.lo.y() - grid_origin.y()) / kGridCell));
    const int j1 = static_cast<int>(std::floor((p.hi.y() - grid_origin.y()) / kGridCell));
    for (int j = std::max(0, j0); j <= std::min(grid_ny - 1, j1); ++j) {
      for (int i = std::max(0, i0); i <= std::min(grid_nx - 1, i1); ++i) {
        cells[static_cast<std::size_t>(j) * grid_nx + i].push_back(static_cast<int>(k));
      }
    }
  }
  cell_start.assign(cells.size() + 1, 0);
  cell_tops.assign(cells.size(), 0.0);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    cell_start[c + 1] = cell_start[c] + static_cast<int>(cells[c].size());
    cell_prims.insert(cell_prims.end(), cells[c].begin(), cells[c].end());
    for (int k : cells[c]) {
      cell_tops[c] = std::max(cell_tops[c], prims[static_cast<std::size_t>(k)].hi.z());
    }
  }
}

void Renderer::Impl::BuildGround() {
  ground_nx = static_cast<int>(std::ceil((scene.max_xy.x() - scene.min_xy.x()) / kGroundRaster));
  ground_ny = static_cast<int>(std::ceil((scene.max_xy.y() - scene.min_xy.y()) / kGroundRaster));
  ground.assign(static_cast<std::size_t>(ground_nx) * ground_ny, 0);
  auto cell_range = [&](double lo, double hi, double origin, int n, int* a, int* b) {
    *a = std::max(0, static_cast<int>(std::floor((lo - origin) / kGroundRaster)));
    *b = std::min(n - 1, static_cast<int>(std::floor((hi - origin) / kGroundRaster)));
  };
  auto add_surface = [&](Surface s) {
    if (surfaces.size() >= 254) return 0;
    surfaces.push_back(s);
    return static_cast<int>(surfaces.size());
  };
  for (const GroundArea& area : scene.ground_areas) {
    const int id = add_surface({area.kind, area.tile_m, false});
    if (id == 0) break;
    int i0, i1, j0, j1;
    cell_range(area.min_xy.x(), area.max_xy.x(), scene.min_xy.x(), ground_nx, &i0, &i1);
    cell_range(area.min_xy.y(), area.max_xy.y(), scene.min_xy.y(), ground_ny, &j0, &j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) ground[static_cast<std::size_t>(j) * ground_nx + i] = id;
    }
  }
  const int marking_id = add_surface({GroundKind::kAsphalt, 1, true});
  for (const GroundStrip& strip : scene.ground_strips) {
    const int id = add_surface({strip.kind, 1, false});
    if (id == 0) break;
    std::vector<Eigen::Vector2d> line = strip.polyline;
    if (line.size() == 1) line.push_back(line.front());
    double along = 0;
    for (std::size_t s = 1; s < line.size(); ++s) {
      const Eigen::Vector2d a = line[s - 1], ab = line[s] - line[s - 1];
      const double length = ab.norm();
      const double half = 0.5 * strip.width_m;
      int i0, i1, j0, j1;
      cell_range(std::min(a.x(), line[s].x()) - half, std::max(a.x(), line[s].x()) + half,
                 scene.min_xy.x(), ground_nx, &i0, &i1);
      cell_range(std::min(a.y(), line[s].y()) - half, std::max(a.y(), line[s].y()) + half,
                 scene.min_xy.y(), ground_ny, &j0, &j1);
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          const Eigen::Vector2d q(scene.min_xy.x() + (i + 0.5) * kGroundRaster,
                                  scene.min_xy.y() + (j + 0.5) * kGroundRaster);
          const double t =
              length > 0 ? std::clamp((q - a).dot(ab) / (length * length), 0.0, 1.0) : 0.0;
          const double distance = (q - (a + t * ab)).norm();
          if (distance > half) continue;
          std::uint8_t value = static_cast<std::uint8_t>(id);
          // Dashed centre line: 3 m dashes, 3 m gaps, 0.15 m wide.
          if (strip.center_line && marking_id != 0 && distance < 0.075 && t > 0 && t < 1 &&
              std::fmod(along + t * length, 6.0) < 3.0) {
            value = static_cast<std::uint8_t>(marking_id);
          }
          std::uint8_t& cell = ground[static_cast<std::size_t>(j) * ground_nx + i];
          if (cell != marking_id || value == marking_id) cell = value;
        }
      }
      along += length;
    }
  }
}

namespace {

// Limits [t_begin, t_end] to the slab of heights that contains prims; false when the ray
// misses the slab.
inline bool ClipToPrimHeights(const Ray& ray, double max_height, double* t_begin, double* t_end) {
  const double oz = ray.origin.z(), dz = ray.dir.z();
  if (dz > 0) {
    if (oz >= max_height) return false;
    *t_end = std::min(*t_end, (max_height - oz) / dz);
  } else if (dz < 0) {
    if (oz > max_height) *t_begin = (max_height - oz) / dz;
    *t_end = std::min(*t_end, -oz / dz);  // nothing below the ground
  } else if (oz > max_height || oz < 0) {
    return false;
  }
  return true;
}

// Limits [t_begin, t_end] to the grid's rectangle; false when a ray parallel to one of its
// sides passes outside.
inline bool ClipToGridRectangle(const Ray& ray, const Eigen::Vector2d& grid_origin, int grid_nx,
                                int grid_ny, double* t_begin, double* t_end) {
  const double gx0 = grid_origin.x(), gy0 = grid_origin.y();
  const double gx1 = gx0 + grid_nx * kGridCell, gy1 = gy0 + grid_ny * kGridCell;
  for (int axis = 0; axis < 2; ++axis) {
    const double o = ray.origin[axis], inv = ray.inv_dir[axis];
    const double lo = axis == 0 ? gx0 : gy0, hi = axis == 0 ? gx1 : gy1;
    if (std::isinf(inv)) {
      if (o < lo || o > hi) return false;
      continue;
    }
    double a = (lo - o) * inv, b = (hi - o) * inv;
    if (a > b) std::swap(a, b);
    *t_begin = std::max(*t_begin, a);
    *t_end = std::min(*t_end, b);
  }
  return true;
}

// State of the cell-by-cell walk of a ray over the ground grid: the current cell, the step
// towards the next one, and the ray distances at which the next cell edges are crossed.
struct GridWalk {
  int ix = 0, iy = 0;
  int step_x = 1, step_y = 1;
  double delta_x = 0, delta_y = 0;
  double next_x = kInf, next_y = kInf;
};

inline GridWalk StartGridWalk(const Ray& ray, double t_begin, const Eigen::Vector2d& grid_origin,
                              int grid_nx, int grid_ny) {
  const double gx0 = grid_origin.x(), gy0 = grid_origin.y();
  const double px = ray.origin.x() + t_begin * ray.dir.x();
  const double py = ray.origin.y() + t_begin * ray.dir.y();
  GridWalk walk;
  walk.ix = std::clamp(static_cast<int>(std::floor((px - gx0) / kGridCell)), 0, grid_nx - 1);
  walk.iy = std::clamp(static_cast<int>(std::floor((py - gy0) / kGridCell)), 0, grid_ny - 1);
  walk.step_x = ray.dir.x() > 0 ? 1 : -1;
  walk.step_y = ray.dir.y() > 0 ? 1 : -1;
  walk.delta_x = std::abs(kGridCell * ray.inv_dir.x());
  walk.delta_y = std::abs(kGridCell * ray.inv_dir.y());
  if (ray.dir.x() != 0) {
    const double edge = gx0 + (walk.ix + (walk.step_x > 0 ? 1 : 0)) * kGridCell;
    walk.next_x = (edge - ray.origin.x()) * ray.inv_dir.x();
  }
  if (ray.dir.y() != 0) {
    const double edge = gy0 + (walk.iy + (walk.step_y > 0 ? 1 : 0)) * kGridCell;
    walk.next_y = (edge - ray.origin.y()) * ray.inv_dir.y();
  }
  return walk;
}

// Moves the walk into the next cell along the ray; false when that leaves the grid.
inline bool StepGridWalk(int grid_nx, int grid_ny, GridWalk* walk) {
  if (walk->next_x < walk->next_y) {
    walk->ix += walk->step_x;
    walk->next_x += walk->delta_x;
    if (walk->ix < 0 || walk->ix >= grid_nx) return false;
  } else {
    walk->iy += walk->step_y;
    walk->next_y += walk->delta_y;
    if (walk->iy < 0 || walk->iy >= grid_ny) return false;
  }
  return true;
}

// The intersection test for the prim's shape; `detail` is the box axis or cylinder part hit.
inline bool IntersectPrim(const Ray& ray, const Prim& p, double t_max, double* t, int* detail) {
  switch (p.type) {
    case PrimType::kBox:
      return IntersectBox(ray, p.lo, p.hi, t_max, t, detail);
    case PrimType::kCylinder:
      return IntersectCylinder(ray, p, t_max, t, detail);
    case PrimType::kEllipsoid:
      return IntersectEllipsoid(ray, p, t_max, t);
  }
  return false;
}

}  // namespace

int Renderer::Impl::Trace(const Ray& ray, double t_max, double* t_hit, int* detail,
                          bool any_hit) const {
  // Limit the walk to the slab of heights that contains prims.
  double t_begin = 0, t_end = t_max;
  if (!ClipToPrimHeights(ray, max_height, &t_begin, &t_end)) return -1;
  // Clip to the grid's rectangle.
  if (!ClipToGridRectangle(ray, grid_origin, grid_nx, grid_ny, &t_begin, &t_end)) return -1;
  if (t_begin > t_end) return -1;

  GridWalk walk = StartGridWalk(ray, t_begin, grid_origin, grid_nx, grid_ny);
  double best = t_end;
  int best_prim = -1, best_detail = 0;
  while (true) {
    const int cell = walk.iy * grid_nx + walk.ix;
    for (int k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
      const Prim& p = prims[static_cast<std::size_t>(cell_prims[k])];
      double t = 0;
      int d = 0;
      const bool hit = IntersectPrim(ray, p, best, &t, &d);
      if (hit && t < best) {
        if (any_hit) {
          *t_hit = t;
          *detail = d;
          return cell_prims[k];
        }
        best = t;
        best_prim = cell_prims[k];
        best_detail = d;
      }
    }
    const double cell_exit = std::min(walk.next_x, walk.next_y);
    if (best_prim >= 0 && best <= cell_exit) break;
    if (cell_exit > t_end) break;
    if (!StepGridWalk(grid_nx, grid_ny, &walk)) break;
  }
  if (best_prim >= 0) {
    *t_hit = best;
    *detail = best_detail;
  }
  return best_prim;
}

bool Renderer::Impl::Occluded(const Ray& ray, double t_max,
                              const std::vector<double>* reach) const {
  if (reach && ray.dir.z() > 0) {
    const int i = static_cast<int>(std::floor((ray.origin.x() - grid_origin.x()) / kGridCell));
    const int j = static_cast<int>(std::floor((ray.origin.y() - grid_origin.y()) / kGridCell));
    if (i >= 0 && j >= 0 && i < grid_nx && j < grid_ny) {
      // A millimetre above the highest top the ray can meet: rounding in the intersection
      // tests is far smaller.
      const double top = (*reach)[static_cast<std::size_t>(j) * grid_nx + i] + 1e-3;
      if (top < max_height) {
        if (ray.origin.z() >= top) return false;
        t_max = std::min(t_max, (top - ray.origin.z()) / ray.dir.z());
      }
    }
  }
  double t = 0;
  int detail = 0;
  return Trace(ray, t_max, &t, &detail, true) >= 0;
}

std::shared_ptr<const std::vector<double>> Renderer::Impl::ShadowReach(
    const Eigen::Vector3d& sun) const {
  std::lock_guard lock(shadow_reach_mutex);
  for (const auto& [direction, reach] : shadow_reach_cache) {
    if (direction == sun) return reach;
  }
  ShadowGrid grid;
  grid.origin = grid_origin;
  grid.nx = grid_nx;
  grid.ny = grid_ny;
  grid.cell_m = kGridCell;
  grid.cell_tops = cell_tops;
  auto reach = std::make_shared<const std::vector<double>>(ShadowReachTops(grid, sun, max_height));
  shadow_reach_cache.emplace_back(sun, reach);
  return reach;
}

RayHit Renderer::Impl::Cast(const Ray& ray, double max_distance, int* prim_index, int* detail,
                            const Skyline* skyline) const {
  RayHit hit;
  double t = 0;
  *prim_index = skyline && skyline->Clears(ray.dir) ? -1 : Trace(ray, max_distance, &t, detail);
  if (*prim_index >= 0) {
    const Prim& p = prims[static_cast<std::size_t>(*prim_index)];
    hit.hit = true;
    hit.distance_m = t;
    hit.point = ray.origin + t * ray.dir;
    hit.label = p.label;
    switch (p.type) {
      case PrimType::kBox: {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[*detail] = ray.dir[*detail] > 0 ? -1 : 1;
        hit.normal = n;
        break;
      }
      case PrimType::kCylinder:
        if (*detail == 1) {
          hit.normal = Eigen::Vector3d::UnitZ();
        } else {
          hit.normal =
              Eigen::Vector3d(hit.point.x() - p.center.x(), hit.point.y() - p.center.y(), 0)
                  .normalized();
        }
        break;
      case PrimType::kEllipsoid:
        hit.normal =
            (hit.point - p.center).cwiseProduct(p.inv_radii).cwiseProduct(p.inv_radii).normalized();
        break;
    }
    return hit;
  }
  if (ray.dir.z() < 0) {
    const double tg = -ray.origin.z() / ray.dir.z();
    if (tg > 0 && tg < max_distance) {
      hit.hit = true;
      hit.distance_m = tg;
      hit.point = ray.origin + tg * ray.dir;
      hit.point.z() = 0;
      hit.normal = Eigen::Vector3d::UnitZ();
      hit.label = ObjectClass::kUniform;
    }
  }
  return hit;
}

int Renderer::Impl::GroundSurfaceAt(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - scene.min_xy.x()) / kGroundRaster));
  const int j = static_cast<int>(std::floor((y - scene.min_xy.y()) / kGroundRaster));
  if (i < 0 || j < 0 || i >= ground_nx || j >= ground_ny) return 0;
  return ground[static_cast<std::size_t>(j) * ground_nx + i];
}

Rgb Renderer::Impl::ShadeGround(const Eigen::Vector3d& p, const Condition& c) const {
  const int id = GroundSurfaceAt(p.x(), p.y());
  const std::uint32_t seed = static_cast<std::uint32_t>(scene.seed);
  if (id == 0) {
    Rgb lawn = LawnColor(scene.lawn_color, c.season);
    const double patches = ValueNoise2(p.x() * 0.4, p.y() * 0.4, seed + 11);
    const double grass = ValueNoise2(p.x() * 9.0, p.y() * 9.0, seed + 12);
    return lawn * ((0.75 + 0.4 * patches) * (0.75 + 0.5 * grass));
  }
  const Surface& s = surfaces[static_cast<std::size_t>(id - 1)];
  if (s.marking) return Rgb(0.85, 0.85, 0.8);
  switch (s.kind) {
    case GroundKind::kAsphalt: {
      const double n = Fbm2(p.x() * 4.0, p.y() * 4.0, seed + 21, 2);
      return Rgb(0.23, 0.23, 0.24) * (0.75 + 0.5 * n);
    }
    case GroundKind::kPaving: {
      const double u = p.x() / s.tile_m, v = p.y() / s.tile_m;
      const double fu = u - std::floor(u), fv = v - std::floor(v);
      if (fu < 0.04 || fv < 0.04) return Rgb(0.26, 0.25, 0.23);
      const double tile =
          HashUnit(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)), 0, seed + 31);
      const double n = ValueNoise2(p.x() * 6.0, p.y() * 6.0, seed + 32);
      return Rgb(0.58, 0.54, 0.49) * ((0.75 + 0.35 * tile) * (0.85 + 0.3 * n));
    }
    case GroundKind::kGravel: {
      const double n = Fbm2(p.x() * 7.0, p.y() * 7.0, seed + 41, 2);
      return Rgb(0.56, 0.50, 0.42) * (0.65 + 0.6 * n);
    }
  }
  return Rgb(0.5, 0.5, 0.5);
}

Rgb Renderer::Impl::ShadePrim(const Prim& prim, int detail, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& n, const Condition& c) const {
  switch (prim.material) {
    case Material::kFacade: {
      const SceneBuilding& b = scene.buildings[static_cast<std::size_t>(prim.owner)];
      if (detail == 2) return RoofColor(b, p);
      // The facade's horizontal coordinate runs along the wall.
      const bool x_face = detail == 0;
      const double u = x_face ? p.y() - b.min_xy.y() : p.x() - b.min_xy.x();
      const double length = x_face ? b.max_xy.y() - b.min_xy.y() : b.max_xy.x() - b.min_xy.x();
      const int face = detail * 2 + (n[detail] > 0 ? 1 : 0);
      return FacadeColor(b, face, u, length, p.z());
    }
    case Material::kTrunk: {
      const SceneTree& t = scene.trees[static_cast<std::size_t>(prim.owner)];
      const double angle = std::atan2(p.y() - t.trunk_xy.y(), p.x() - t.trunk_xy.x());
      const double bark =
          ValueNoise2(angle * 3.0, p.z() * 6.0, static_cast<std::uint32_t>(t.texture_seed));
      return Rgb(0.30, 0.22, 0.15) * (0.6 + 0.6 * bark);
    }
    case Material::kCrown: {
      const SceneTree& t = scene.trees[static_cast<std::size_t>(prim.owner)];
      return FoliageColor(t, c.season, p);
    }
    case Material::kPole:
      return scene.props[static_cast<std::size_t>(prim.owner)].color;
    case Material::kBench: {
      const SceneProp& sp = scene.props[static_cast<std::size_t>(prim.owner)];
      const double slat = std::fmod(p.z() * 8.0 + (p.x() + p.y()) * 6.0, 1.0);
      return sp.color * (slat < 0.2 ? 0.6 : 1.0);
    }
    case Material::kHedge: {
      const SceneProp& sp = scene.props[static_cast<std::size_t>(prim.owner)];
      const double leaf = Fbm3(p.x() * 5.0, p.y() * 5.0, p.z() * 5.0, 97, 2);
      return sp.color * (0.55 + 0.9 * leaf);
    }
  }
  return Rgb(0.5, 0.5, 0.5);
}

Rgb Renderer::Impl::Sky(const Eigen::Vector3d& dir, const Lighting& l) const {
  const Condition& c = *l.condition;
  const double elevation = std::max(0.0, dir.z());
  const double e = 1.0 - elevation;
  const double w = e * e * e;
  Rgb sky = l.zenith * (1 - w) + l.horizon * w;
  const double cos_sun = dir.dot(l.sun);
  const double clear = 1 - c.overcast;
  if (cos_sun > 0) {
    const double c2 = cos_sun * cos_sun, c4 = c2 * c2;
    sky += Rgb(1.0, 0.9, 0.7) * (0.25 * clear * c.sun_strength * c4 * c4);
  }
  // Clouds on a horizontal layer; fade towards the horizon where the layer is far away.
  if (dir.z() > 0.02) {
    const double t = scene.sky.cloud_height_m / dir.z();
    const double x = (dir.x() * t) / scene.sky.cloud_scale_m;
    const double y = (dir.y() * t) / scene.sky.cloud_scale_m;
    const double n = Fbm2(x, y, static_cast<std::uint32_t>(scene.sky.cloud_seed), 4);
    const double cover = std::max(c.cloud_cover, c.overcast);
    const double threshold = 1.0 - cover;
    double density = Clamp01((n - threshold + 0.15) / 0.3);
    density *= Clamp01((dir.z() - 0.02) / 0.15);
    const double lit = 0.85 + 0.15 * c.sun_strength * clear;
    const Rgb cloud = Rgb(0.93, 0.93, 0.94) * lit * (0.8 + 0.25 * n) * (1 - 0.35 * c.overcast);
    sky = sky * (1 - density) + cloud * density;
  }
  if (cos_sun > 0.99995 && c.overcast < 0.5) sky = Rgb(1.5, 1.45, 1.3) * c.sun_strength;
  return sky;
}

Rgb Renderer::Impl::Light(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                          const Lighting& l) const {
  const Condition& c = *l.condition;
  const double ambient = c.ambient * (0.6 + 0.4 * n.z());
  const double ndl = n.dot(l.sun);
  double direct = 0;
  if (ndl > 0 && c.sun_strength > 0) {
    direct = 0.8 * c.sun_strength * ndl;
    if (l.shadows && c.overcast < 0.95) {
      const Ray shadow = MakeRay(p + n * 1e-4, l.sun);
      if (Occluded(shadow, kInf, l.shadow_reach)) direct *= c.overcast;
    }
  }
  return l.sky_light * ambient + l.sun_color * direct;
}

Skyline Renderer::Impl::SkylineAt(const Eigen::Vector3d& origin) const {
  std::vector<Skyline::Box> boxes;
  boxes.reserve(prims.size());
  for (const Prim& p : prims) boxes.push_back({p.lo, p.hi});
  return Skyline(origin, boxes);
}

Rgb Renderer::Impl::Radiance(const Ray& ray, const Lighting& l, const Skyline* skyline,
                             ObjectClass* label, float* depth) const {
  int prim_index = -1, detail = 0;
  const RayHit hit = Cast(ray, l.max_distance, &prim_index, &detail, skyline);
  if (!hit.hit) {
    *label = ObjectClass::kSky;
    *depth = std::numeric_limits<float>::infinity();
    return Sky(ray.dir, l);
  }
  *label = hit.label;
  *depth = static_cast<float>(hit.distance_m);
  const Condition& c = *l.condition;
  const Rgb albedo = prim_index >= 0 ? ShadePrim(prims[static_cast<std::size_t>(prim_index)],
                                                 detail, hit.point, hit.normal, c)
                                     : ShadeGround(hit.point, c);
  Rgb color = albedo.cwiseProduct(Light(hit.point, hit.normal, l));
  // Aerial perspective: distant surfaces fade towards the horizon colour.
  const double haze = 1.0 - std::exp(-hit.distance_m / 700.0);
  return color * (1 - haze) + l.horizon * haze;
}

Renderer::Renderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const Scene& Renderer::scene() const { return impl_->scene; }

RayHit Renderer::CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  int prim = -1, detail = 0;
  return impl_->Cast(MakeRay(origin, direction.normalized()), kInf, &prim, &detail);
}

namespace {

// Equirectangular bearings separate into a longitude per column and a latitude per row
// (at every sub-pixel offset), so the trigonometry is done once per column and row.
struct EquirectTables {
  std::vector<double> sin_lon, cos_lon, sin_lat, cos_lat;
};

EquirectTables MakeEquirectTables(int width, int height, int ss) {
  EquirectTables tables;
  for (int x = 0; x < width * ss; ++x) {
    const double u = (x + 0.5) / ss - 0.5;
    const double lon = ((u + 0.5) / width - 0.5) * 2 * kPi;
    tables.sin_lon.push_back(std::sin(lon));
    tables.cos_lon.push_back(std::cos(lon));
  }
  for (int y = 0; y < height * ss; ++y) {
    const double v = (y + 0.5) / ss - 0.5;
    const double lat = ((v + 0.5) / height - 0.5) * kPi;
    tables.sin_lat.push_back(std::sin(lat));
    tables.cos_lat.push_back(std::cos(lat));
  }
  return tables;
}

// What the primary rays of one render need to find the bearing of a sub-pixel sample.
struct SampleGeometry {
  const Camera* camera = nullptr;
  bool equirect = false;
  bool simple_pinhole = false;
  int ss = 1;                              // supersampling factor per axis
  const EquirectTables* tables = nullptr;  // equirectangular cameras only
};

// Camera-frame bearing of sample `s` of pixel (x, y).
Eigen::Vector3d SampleBearing(const SampleGeometry& g, int x, int y, int s) {
  const int ss = g.ss;
  const double du = ss == 1 ? 0.0 : ((s % 2) - 0.5) * 0.5;
  const double dv = ss == 1 ? 0.0 : ((s / 2) - 0.5) * 0.5;
  if (g.equirect) {
    const EquirectTables& t = *g.tables;
    const std::size_t col = static_cast<std::size_t>(x * ss + s % ss);
    const std::size_t row = static_cast<std::size_t>(y * ss + s / ss);
    return Eigen::Vector3d(t.cos_lat[row] * t.sin_lon[col], t.sin_lat[row],
                           t.cos_lat[row] * t.cos_lon[col]);
  }
  const double u = x + du, v = y + dv;
  const Camera& camera = *g.camera;
  if (g.simple_pinhole) {
    return Eigen::Vector3d((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy(), 1)
        .normalized();
  }
  return camera.Unproject(Eigen::Vector2d(u, v));
}

// The label and depth of a pixel from its samples: with supersampling, the most frequent
// label, and the nearest depth among the samples that carry it.
struct PixelLabel {
  ObjectClass label;
  float depth;
};

PixelLabel MergeSamples(int ss, const ObjectClass (&labels)[4], const float (&depths)[4]) {
  ObjectClass label = labels[0];
  float depth = depths[0];
  if (ss > 1) {
    int best_count = 0;
    for (int a = 0; a < 4; ++a) {
      int count = 0;
      for (int b = 0; b < 4; ++b) count += labels[b] == labels[a];
      if (count > best_count) {
        best_count = count;
        label = labels[a];
      }
    }
    depth = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 4; ++a) {
      if (labels[a] == label) depth = std::min(depth, depths[a]);
    }
  }
  return {label, depth};
}

// The 8-bit BGR value of a pixel's radiance, with the sensor noise when `sigma` > 0.
void WriteColor(const Rgb& sum, const Eigen::Vector3d& gain, double sigma, std::uint64_t noise_seed,
                std::uint64_t pixel, cv::Vec3b* out) {
  for (int ch = 0; ch < 3; ++ch) {
    double value = sum[ch] * gain[ch];
    if (sigma > 0) value += sigma * GaussianFromHash(HashMix(pixel * 3 + ch, noise_seed));
    // BGR order.
    (*out)[2 - ch] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
  }
}

}  // namespace

RenderResult Renderer::Render(const Camera& camera, const Rigid3d& world_from_cam,
                              const Condition& condition, const RenderOptions& options) const {
  options.Check();
  condition.Check();
  CheckOption(camera.width() > 0 && camera.height() > 0, "camera", "must have a positive size");
  CheckRenderSize(camera);
  const int width = camera.width(), height = camera.height();
  RenderResult result;
  result.color.create(height, width, CV_8UC3);
  result.labels.create(height, width, CV_8UC1);
  result.depth.create(height, width, CV_32FC1);
  const Eigen::Matrix3d rotation = world_from_cam.RotationMatrix();
  const Eigen::Vector3d origin = world_from_cam.translation;
  const bool equirect = camera.model() == CameraModel::kEquirectangular;
  const bool simple_pinhole = !equirect && !camera.HasDistortion();
  const Eigen::Vector3d gain = condition.white_balance * condition.exposure * 255.0;
  const int ss = options.supersample;
  Lighting lighting = MakeLighting(condition, options);
  // Shadow rays are cast when the sun shines and the sky is not overcast (Light); a sun
  // within about 6 degrees of the horizon gains nothing from the reach table.
  std::shared_ptr<const std::vector<double>> shadow_reach;
  if (options.shadows && condition.overcast < 0.95 && condition.sun_strength > 0 &&
      lighting.sun.z() > 0.1) {
    shadow_reach = impl_->ShadowReach(lighting.sun);
    lighting.shadow_reach = shadow_reach.get();
  }
  EquirectTables tables;
  if (equirect) tables = MakeEquirectTables(width, height, ss);
  const SampleGeometry geometry{&camera, equirect, simple_pinhole, ss, &tables};
  // Every primary ray starts at the camera centre: rays above the skyline seen from there
  // (about the upper third of a panorama) see the sky without a walk through the grid.
  const Skyline skyline = impl_->SkylineAt(origin);
  const double sigma = options.sensor_noise ? condition.noise_sigma : 0.0;
  ParallelFor(
      static_cast<std::size_t>(height),
      [&](std::size_t row_index) {
        const int y = static_cast<int>(row_index);
        auto* color_row = result.color.ptr<cv::Vec3b>(y);
        auto* label_row = result.labels.ptr<std::uint8_t>(y);
        auto* depth_row = result.depth.ptr<float>(y);
        for (int x = 0; x < width; ++x) {
          Rgb sum = Rgb::Zero();
          ObjectClass labels[4];
          float depths[4];
          for (int s = 0; s < ss * ss; ++s) {
            const Eigen::Vector3d dir = SampleBearing(geometry, x, y, s);
            const Ray ray = MakeRay(origin, rotation * dir);
            sum += impl_->Radiance(ray, lighting, &skyline, &labels[s], &depths[s]);
          }
          sum /= ss * ss;
          const PixelLabel merged = MergeSamples(ss, labels, depths);
          label_row[x] = static_cast<std::uint8_t>(merged.label);
          depth_row[x] = merged.depth;
          const std::uint64_t pixel = static_cast<std::uint64_t>(y) * width + x;
          WriteColor(sum, gain, sigma, options.noise_seed, pixel, &color_row[x]);
        }
      },
      options.threads);
  return result;
}

}  // namespace viewseq
