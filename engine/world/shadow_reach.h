#pragma once

#include <vector>

#include <Eigen/Core>

namespace viewseq {

// The renderer's ground grid as the shadow reach needs it: nx x ny square cells of `cell_m`
// from `origin`, and per cell (row-major, y outer) the highest top of the prims it lists
// (0 when it lists none).
struct ShadowGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  double cell_m = 1;
  std::vector<double> cell_tops;
};

// For rays towards one sun direction (unit, rising: sun.z() > 0), per cell: the highest prim
// top that a ray starting anywhere in the cell, at any height from the ground up, can meet
// before it rises above `max_height` (the tallest top). A shadow ray from that cell that is
// above this height can hit nothing, so the renderer stops it there instead of walking on to
// `max_height`. Conservative: the cells within one cell of the line from the cell's centre
// towards the sun (sampled every eighth of a cell) are all counted, which covers every
// start point of the cell (at most half a diagonal, 0.71 cells, from the centre).
std::vector<double> ShadowReachTops(const ShadowGrid& grid, const Eigen::Vector3d& sun,
                                    double max_height);

}  // namespace viewseq
