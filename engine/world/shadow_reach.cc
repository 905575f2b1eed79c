#include "engine/world/shadow_reach.h"

#include <algorithm>
#include <cmath>

namespace viewseq {

std::vector<double> ShadowReachTops(const ShadowGrid& grid, const Eigen::Vector3d& sun,
                                    double max_height) {
  const int nx = grid.nx, ny = grid.ny;
  std::vector<double> reach(static_cast<std::size_t>(nx) * ny, max_height);
  const double horizontal = std::hypot(sun.x(), sun.y());
  if (!(sun.z() > 0) || nx <= 0 || ny <= 0) return reach;
  // The largest top within one cell (3 x 3 block) of each cell.
  std::vector<double> block(reach.size(), 0.0);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      double top = 0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= nx || jj >= ny) continue;
          top = std::max(top, grid.cell_tops[static_cast<std::size_t>(jj) * nx + ii]);
        }
      }
      block[static_cast<std::size_t>(j) * nx + i] = top;
    }
  }
  // Horizontal distance a ray from the ground covers before it is above max_height, plus a
  // cell for the start point's offset from the centre.
  const double length_cells = max_height * horizontal / sun.z() / grid.cell_m + 1.0;
  const double sample = 0.125;
  const int samples = static_cast<int>(std::ceil(length_cells / sample)) + 1;
  const double ux = horizontal > 0 ? sun.x() / horizontal : 0.0;
  const double uy = horizontal > 0 ? sun.y() / horizontal : 0.0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      double top = 0;
      int last = -1;
      for (int s = 0; s < samples; ++s) {
        const double x = i + 0.5 + ux * s * sample, y = j + 0.5 + uy * s * sample;
        const int ci = static_cast<int>(std::floor(x)), cj = static_cast<int>(std::floor(y));
        // Outside the grid there are no prims, but the block of a border cell still counts.
        if (ci < -1 || cj < -1 || ci > nx || cj > ny) break;
        const int cell = std::clamp(cj, 0, ny - 1) * nx + std::clamp(ci, 0, nx - 1);
        if (cell == last) continue;
        last = cell;
        top = std::max(top, block[static_cast<std::size_t>(cell)]);
      }
      reach[static_cast<std::size_t>(j) * nx + i] = std::min(top, max_height);
    }
  }
  return reach;
}

}  // namespace viewseq
