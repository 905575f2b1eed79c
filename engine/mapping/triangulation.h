#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace viewseq {

// Two-ray triangulation is engine/geometry/triangulation.h; this adds the many-view case the
// posed-image maps need.

// The point nearest (least squares) to all rays; `rays[i]` starts at `centers[i]`. Returns
// nullopt with fewer than two rays, a degenerate system or a point behind any camera.
std::optional<Eigen::Vector3d> TriangulateMultipleRays(const std::vector<Eigen::Vector3d>& centers,
                                                       const std::vector<Eigen::Vector3d>& rays);

}  // namespace viewseq
