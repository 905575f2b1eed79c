#include "widgets/route_heading.h"

#include <cmath>

#include <Eigen/Geometry>

namespace viewseq::widgets {
namespace {

constexpr double kMinSegmentM = 1e-9;

// The segment (from, to) whose direction is the heading at `index`; nullopt without one.
std::optional<std::pair<int, int>> HeadingSegment(const std::vector<Eigen::Vector2d>& v,
                                                  int index) {
  const int n = static_cast<int>(v.size());
  if (index < 0 || index >= n || n < 2) return std::nullopt;
  if (index + 1 < n && (v[index + 1] - v[index]).norm() > kMinSegmentM) {
    return std::pair{index, index + 1};
  }
  if (index == n - 1 && (v[index] - v[index - 1]).norm() > kMinSegmentM) {
    return std::pair{index - 1, index};
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> VertexHeading(const std::vector<Eigen::Vector2d>& vertices, int index) {
  const auto segment = HeadingSegment(vertices, index);
  if (!segment) return std::nullopt;
  const Eigen::Vector2d d = vertices[segment->second] - vertices[segment->first];
  return std::atan2(d.y(), d.x());
}

std::vector<Eigen::Vector2d> WithVertexHeading(std::vector<Eigen::Vector2d> vertices, int index,
                                               double heading_rad) {
  const auto segment = HeadingSegment(vertices, index);
  if (!segment) return vertices;
  const double turn = heading_rad - *VertexHeading(vertices, index);
  const Eigen::Rotation2Dd rotation(turn);
  const Eigen::Vector2d pivot = vertices[segment->first];
  for (std::size_t i = segment->second; i < vertices.size(); ++i) {
    vertices[i] = pivot + rotation * (vertices[i] - pivot);
  }
  return vertices;
}

}  // namespace viewseq::widgets
