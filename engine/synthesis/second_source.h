// Pixels a window's source does not see, taken from other keyframes (the issue's "a second
// source for pixels the first one does not cover"). Pinhole sources cover only their own
// field of view, so a window near the edge of its source's image keeps a hole that another
// image of the same surface fills.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/mapping/map.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq::synthesis_detail {

// Points `record` at keyframe `source` (index into `keyframes`) with the record's own
// geometry: rotation only for the sky rules, else its plane (record.plane_normal .
// X = record.plane_distance_m in the new camera's frame) and, for kPlaneOnGround, the ground
// plane of its ground_inverse_depth. Sets homography (and ground_homography),
// source_from_virtual, virtual_K and source_keyframe; leaves the rule and the figures.
void MapWindowFrom(const std::vector<Keyframe>& keyframes, int source,
                   const Rigid3d& world_from_cam, const Camera& camera, WindowRecord* record);

// For every window of `view` with unfilled pixels, tries the other keyframes in the order of
// the source rule (closest in direction at the window's patch; for sky windows the closest
// viewing direction), at most `candidates` of them that see the patch's side of its plane,
// and fills each still unfilled pixel from the first that sees it (bilinear colour, nearest
// label). Updates the records' unfilled_pixels and second_source_pixels and the view's
// unfilled_pixels. Returns the pixels filled.
int FillFromOtherSources(const std::vector<Keyframe>& keyframes, const KeyframeImages& images,
                         int candidates, int grid_px, GeneratedView* view);

}  // namespace viewseq::synthesis_detail
