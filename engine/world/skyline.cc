#include "engine/world/skyline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace viewseq {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Slope margin: 0.1 mm above a top 100 m away, against rounding of about 1e-14 m there.
constexpr double kSlopeMargin = 1e-6;

// A monotonic stand-in for the angle of (x, y), counter-clockwise from +x, in [0, 4): cheaper
// than atan2 and enough to sort directions into bins. (x, y) must not be (0, 0).
double PseudoAngle(double x, double y) {
  const double r = x / (std::abs(x) + std::abs(y));
  return y >= 0 ? 1 - r : 3 + r;
}

}  // namespace

Skyline::Skyline(const Eigen::Vector3d& origin, const std::vector<Box>& boxes)
    : origin_(origin), slope_(kBins, -kInf) {
  for (const Box& box : boxes) {
    const double x0 = box.lo.x() - origin.x(), x1 = box.hi.x() - origin.x();
    const double y0 = box.lo.y() - origin.y(), y1 = box.hi.y() - origin.y();
    const double dx = std::max({x0, 0.0, -x1}), dy = std::max({y0, 0.0, -y1});
    const double distance = std::hypot(dx, dy);
    if (!(distance > 1e-6)) {  // the origin stands in (or on the edge of) the footprint
      Block(0, kBins - 1, kInf);
      continue;
    }
    // Rising rays pass over a box whose top is below the origin whatever its distance.
    const double rise = box.hi.z() - origin.z();
    const double slope = rise > 0 ? rise / distance : 0.0;
    // The footprint, seen from outside, spans the directions between two of its corners: the
    // arc that leaves out the largest gap between the corners' directions.
    std::array<double, 4> a = {PseudoAngle(x0, y0), PseudoAngle(x1, y0), PseudoAngle(x0, y1),
                               PseudoAngle(x1, y1)};
    std::sort(a.begin(), a.end());
    int gap = 3;  // the gap from a[3] round to a[0]
    double widest = a[0] + 4 - a[3];
    for (int i = 0; i < 3; ++i) {
      if (a[i + 1] - a[i] > widest) {
        widest = a[i + 1] - a[i];
        gap = i;
      }
    }
    const double start = a[(gap + 1) % 4], end = a[gap];
    // One bin more on each side for the rounding of the bins.
    const int first = static_cast<int>(std::floor(start / 4 * kBins)) - 1;
    const int last = static_cast<int>(std::floor(end / 4 * kBins)) + 1;
    Block(first, last < first ? last + kBins : last, slope);
  }
}

void Skyline::Block(int first, int last, double slope) {
  for (int b = first; b <= last; ++b) {
    double& s = slope_[static_cast<std::size_t>(((b % kBins) + kBins) % kBins)];
    s = std::max(s, slope);
  }
}

int Skyline::Bin(double x, double y) const {
  const int b = static_cast<int>(PseudoAngle(x, y) / 4 * kBins);
  return std::clamp(b, 0, kBins - 1);
}

bool Skyline::Clears(const Eigen::Vector3d& dir) const {
  if (!(dir.z() > 0)) return false;
  const double horizontal = std::hypot(dir.x(), dir.y());
  if (!(horizontal > 0)) return false;  // straight up: not worth a special case
  const double bound = slope_[static_cast<std::size_t>(Bin(dir.x(), dir.y()))];
  return dir.z() > (bound + kSlopeMargin) * horizontal;
}

}  // namespace viewseq
