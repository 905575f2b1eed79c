#pragma once

#include <vector>

#include <Eigen/Core>

namespace viewseq {

// The skyline seen from one point, for the rays of one render that all start there: per bin
// of horizontal direction, an upper bound of the slope (height above the point over
// horizontal distance) of every box in that direction. A rising ray steeper than the bound
// of its bin passes above every box, so the renderer need not walk its grid.
class Skyline {
 public:
  // Axis-aligned boxes standing in the scene (their bounding boxes are enough: the bound
  // only has to be at least the slope of every point of a box).
  struct Box {
    Eigen::Vector3d lo, hi;
  };

  Skyline(const Eigen::Vector3d& origin, const std::vector<Box>& boxes);

  // True when a ray from the origin along `dir` rises above every box (with a margin far
  // larger than the rounding of the intersection tests); false when it may hit one.
  bool Clears(const Eigen::Vector3d& dir) const;

 private:
  static constexpr int kBins = 2048;
  int Bin(double x, double y) const;
  void Block(int first, int last, double slope);

  Eigen::Vector3d origin_;
  std::vector<double> slope_;  // per bin; +inf when a box stands over the origin
};

}  // namespace viewseq
