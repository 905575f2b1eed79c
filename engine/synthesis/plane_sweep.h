#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"
#include "engine/mapping/map.h"
#include "engine/synthesis/keyframe_images.h"

// The depth of a window the map has no point in, from the source images alone
// (SynthesisOptions::sweep_empty_windows, rule swept_plane): fronto-parallel planes at depths
// from near to far are tried, each carrying the window's sample rays into a reference keyframe
// and two partners beside it; the depth at which the three images agree best is the
// window's, when they agree there clearly better than at infinity. A sparse map has no
// points on the facades across an open square (too little parallax from the road), and the
// sky rule pastes them as if at infinity, so they stand too low in a view nearer to them.
namespace viewseq::synthesis_detail {

// The keyframes a sweep compares: the reference and up to two partners (-1: none).
struct SweepSources {
  int reference = -1;
  std::array<int, 2> partners = {-1, -1};
};

// The reference and the nearest keyframe before it and after it (in keyframe order) that is
// at least `baseline_m` from it.
SweepSources ChooseSweepSources(const std::vector<Keyframe>& keyframes, int reference,
                                double baseline_m);

struct SweepResult {
  double depth = 0;  // along the view's axis, metres; 0 when no depth wins
  double score = 0;  // mean zero-normalised cross-correlation at that depth
  double infinity_score = 0;
};

// Sweeps `depths_m` (ascending) for the window whose sample rays (camera frame, z = 1) are
// `rays`, in the view at `world_from_cam`. A depth wins when the reference's samples vary
// (grey standard deviation at least `min_texture_grey`), its score is at least `min_score`,
// exceeds the score at infinity by `min_margin` and is not the farthest depth tried.
SweepResult SweepWindowDepth(const KeyframeImages& images, const std::vector<Keyframe>& keyframes,
                             const SweepSources& sources, const Rigid3d& world_from_cam,
                             const std::vector<Eigen::Vector3d>& rays,
                             const std::vector<double>& depths_m, double min_texture_grey,
                             double min_score, double min_margin);

// The depths a sweep tries: geometric from `near_m` to `far_m` in `count` steps.
std::vector<double> SweepDepths(double near_m, double far_m, int count);

}  // namespace viewseq::synthesis_detail
