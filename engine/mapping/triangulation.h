#pragma once

#include <optional>

#include <Eigen/Core>

#include "engine/geometry/rigid3d.h"

namespace viewseq {

// Triangulates one point from two rays given in world coordinates: the midpoint of the
// shortest segment between the rays, refined to minimise the angular error of both rays.
// `center_a/b` are camera centres, `ray_a/b` unit directions in world coordinates. Returns
// nullopt when the rays are parallel or the point lies behind either camera.
std::optional<Eigen::Vector3d> TriangulateRays(const Eigen::Vector3d& center_a,
                                               const Eigen::Vector3d& ray_a,
                                               const Eigen::Vector3d& center_b,
                                               const Eigen::Vector3d& ray_b);

// The parallax angle in degrees at `point` between the two camera centres.
double ParallaxAngleDeg(const Eigen::Vector3d& point, const Eigen::Vector3d& center_a,
                        const Eigen::Vector3d& center_b);

}  // namespace viewseq
