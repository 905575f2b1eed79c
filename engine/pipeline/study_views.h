#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/mapping/map.h"
#include "engine/world/renderer.h"

// The study's oracle rungs: what the acquisition frames saw (information bound) and a map
// from rendered depth and true poses (perfect geometry). Private to the localization module.
namespace viewseq {

// Depth panoramas of the acquisition frames at their true poses.
struct DepthPanoramas {
  Camera camera;           // equirectangular
  std::vector<int> frame;  // the acquisition frame of each panorama
  std::vector<Rigid3d> world_from_cam;
  std::vector<Rigid3d> cam_from_world;
  std::vector<cv::Mat> depth;  // CV_32FC1, metres along the ray, +inf for sky
};

// Renders the depth of every `frame_step`-th pose at `width` x width/2 (no shading cost
// beyond the rays; colour is discarded).
DepthPanoramas RenderDepthPanoramas(const Renderer& renderer,
                                    const std::vector<Rigid3d>& world_from_cam, int frame_step,
                                    int width);

// Which pixels of a rendered view show a surface point some panorama saw: a point at depth d
// is seen by a panorama when one of the four depth pixels around its projection lies within
// 3 % + 0.2 m of its distance; sky (infinite depth) is seen when a nearby panorama sees sky in
// that direction. Decided on every `step`-th pixel in both directions and spread to the block.
// Returns CV_8UC1, 255 = seen.
cv::Mat SeenMask(const DepthPanoramas& panoramas, const Camera& camera,
                 const Rigid3d& world_from_cam, const cv::Mat& depth, int step = 2);

// The information bound: `color` with unseen pixels set to `gray`, `labels` with them void.
void ApplySeenMask(const cv::Mat& seen, int gray, cv::Mat* color, cv::Mat* labels);

// Where a dense map puts its keyframes and lifts the panoramas' depth: at the true poses
// (perfect geometry) or at the poses of the visual-odometry map whose keyframes it takes.
enum class DenseMapPoses { kTrue, kMap };

// A map with `keyframes` (at their true poses, `truth` indexed by keyframe id, or at their
// own) and dense points from every `frame_step`-th depth panorama, every `pixel_step`-th
// pixel, up to `max_depth_m`. With kMap a panorama whose frame is no keyframe is skipped.
Map DenseDepthMap(const std::vector<Keyframe>& keyframes, const std::vector<Rigid3d>& truth,
                  const DepthPanoramas& panoramas, DenseMapPoses poses, int frame_step,
                  int pixel_step, double max_depth_m);

// `map` with `count` of its points drawn at random (reproducible from `seed`), in their order.
Map ThinnedMap(const Map& map, std::size_t count, std::uint64_t seed);

}  // namespace viewseq
