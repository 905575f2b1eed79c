#pragma once

#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/world/condition.h"
#include "engine/world/scene.h"

namespace viewseq {

// The largest image the renderer makes (kMaxImagePixels); larger cameras are refused before
// anything is allocated.
inline constexpr std::int64_t kMaxRenderPixels = kMaxImagePixels;

// Throws InputError naming the camera when it has more than kMaxRenderPixels pixels
// (CheckImagePixels).
inline void CheckRenderSize(const Camera& camera) { CheckImagePixels(camera); }

struct RenderOptions {
  // Cast a shadow ray towards the sun from every lit surface point.
  bool shadows = true;
  // 1 = one ray per pixel; 2 = 2x2 supersampling (colour averaged; label and depth of the
  // majority class among the four rays).
  int supersample = 1;
  // Add the condition's sensor noise (per-pixel, from HashMix of pixel and noise_seed).
  bool sensor_noise = true;
  std::uint64_t noise_seed = 0;
  // Worker threads (0 = DefaultThreadCount()).
  int threads = 0;
  // Rays that hit nothing within this distance see the sky.
  double max_distance_m = 2000;

  void Check() const;
};

// Colour, labels and depth rendered from the same rays.
struct RenderResult {
  cv::Mat color;   // CV_8UC3, BGR
  cv::Mat labels;  // CV_8UC1, ObjectClass ids
  cv::Mat depth;   // CV_32FC1, metres along the ray from the camera centre, +inf for sky
};

// The answer of one ray (also useful to tests and tools that probe the scene).
struct RayHit {
  bool hit = false;
  double distance_m = 0;  // along the ray
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  ObjectClass label = ObjectClass::kSky;
};

// CPU ray caster over a scene: a uniform grid on the ground plane indexes the boxes,
// cylinders and ellipsoids; the ground and the sky are analytic. Constructed once per scene
// (builds the grid and the ground material raster); Render is const and thread-safe, and
// deterministic: the same scene, pose, condition and options give the same image bytes for
// any thread count.
class Renderer {
 public:
  explicit Renderer(const Scene& scene);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // Renders through any camera model of engine/geometry. `world_from_cam` is the camera pose
  // (camera x right, y down, z forward). Throws OptionsError for bad options or condition.
  RenderResult Render(const Camera& camera, const Rigid3d& world_from_cam,
                      const Condition& condition, const RenderOptions& options = {}) const;

  // Nearest surface along a ray (direction need not be unit length).
  RayHit CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  const Scene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace viewseq
