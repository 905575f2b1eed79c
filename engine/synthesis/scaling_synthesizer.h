#pragma once

#include <memory>
#include <vector>

#include "engine/mapping/map.h"
#include "engine/synthesis/synthesis_options.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {

// The baseline of the paper's Sec. V: no geometry, only the source image nearest to the
// viewpoint, turned to the viewpoint's heading and scaled about its centre.
//
// With d the displacement from the source camera to the viewpoint along the viewpoint's
// viewing direction and D = options.nominal_depth_m, an object at depth D appears at D - d,
// so the view is magnified by s = D / (D - d) (clamped to [1/max_scale, max_scale]). A new
// pixel x is sampled from the rotated source view at c + (x - c) / s, c the principal point.
// The record of the single "window" (the whole image) holds the mapping.
class ScalingSynthesizer {
 public:
  ScalingSynthesizer(const Map& map, std::shared_ptr<const KeyframeImages> images,
                     const ScalingOptions& options = {});
  // Images from the keyframes' image paths.
  ScalingSynthesizer(const Map& map, const ScalingOptions& options = {});

  GeneratedView Generate(const Rigid3d& world_from_cam) const;
  GeneratedView Generate(const Rigid3d& world_from_cam, const Camera& camera) const;
  // The same, excluding keyframe `excluded` (held-out experiments); -1 excludes none.
  GeneratedView Generate(const Rigid3d& world_from_cam, const Camera& camera,
                         int excluded_keyframe) const;

  // Index of the keyframe nearest to the position of `world_from_cam` (not `excluded`).
  int NearestKeyframe(const Rigid3d& world_from_cam, int excluded_keyframe = -1) const;
  // The scale factor s for a source pose and a viewpoint.
  double ScaleFactor(const Rigid3d& world_from_source, const Rigid3d& world_from_cam) const;

  const ScalingOptions& options() const { return options_; }

 private:
  ScalingOptions options_;
  std::vector<Keyframe> keyframes_;
  std::shared_ptr<const KeyframeImages> images_;
};

}  // namespace viewseq
