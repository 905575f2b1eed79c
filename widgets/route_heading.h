#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace viewseq::widgets {

// The heading of a route at one of its vertices, for numeric entry (the Routes dock): the
// direction of the segment leaving the vertex (the last vertex: of the segment arriving at
// it), in radians counter-clockwise from +x (east). The locations on that segment face this
// way. nullopt without such a segment of non-zero length.
std::optional<double> VertexHeading(const std::vector<Eigen::Vector2d>& vertices, int index);

// The route with the heading at vertex `index` set: the rest of the route after the vertex
// turns rigidly about it (lengths and the angles further on stay as they are); at the last
// vertex, the vertex turns about the one before it. Unchanged when VertexHeading is nullopt.
std::vector<Eigen::Vector2d> WithVertexHeading(std::vector<Eigen::Vector2d> vertices, int index,
                                               double heading_rad);

}  // namespace viewseq::widgets
