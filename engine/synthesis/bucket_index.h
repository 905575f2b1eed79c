#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {

// A convex volume bounded by planes; a point p is inside when n . p + d >= 0 for every plane
// (n, d). Built for a pinhole view (or one window of it) between a near and a far depth.
struct Frustum {
  std::vector<Eigen::Vector4d> planes;  // (n.x, n.y, n.z, d), n pointing inwards
  // Optional: an axis-aligned box holding the whole volume (with a margin against rounding).
  // The index's walks (CountInside, CountInsideExcept, InsideRuns) take a box outside it as
  // outside the volume without testing the planes: the same answers, fewer tests.
  bool has_bounds = false;
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero(), bounds_max = Eigen::Vector3d::Zero();

  // The pyramidal volume of the pixel rectangle `rect` of a pinhole camera at
  // `world_from_cam`, between depths near_m and far_m along the optical axis. The side planes
  // pass through the camera centre and the rectangle's outer pixel edges (rect.x - 0.5 ...).
  // Distortion is ignored. Requires 0 < near_m < far_m.
  static Frustum ForWindow(const Camera& camera, const Rigid3d& world_from_cam,
                           const cv::Rect& rect, double near_m, double far_m);
  // The same for the whole image.
  static Frustum ForView(const Camera& camera, const Rigid3d& world_from_cam, double near_m,
                         double far_m);

  bool Contains(const Eigen::Vector3d& point) const;
  // False only when the axis-aligned box lies completely outside one plane (conservative:
  // may return true for a box that misses the volume).
  bool MayIntersectBox(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max) const;
};

// Map points sorted into fixed-size cubic buckets (the paper's bucketing). A query visits
// only the buckets whose box may intersect the frustum and tests the points in them, so it
// returns exactly the points inside the frustum. Immutable after construction; queries are
// safe from many threads.
class BucketIndex {
 public:
  BucketIndex() = default;
  // Requires bucket_size_m > 0 and finite points (throws InputError naming the point index).
  BucketIndex(const std::vector<Eigen::Vector3d>& points, double bucket_size_m);

  // Indices (into the constructor's vector) of the points inside `frustum`, in increasing
  // bucket order. `buckets_visited` (optional) receives the number of buckets tested point
  // by point.
  std::vector<int> Query(const Frustum& frustum, int* buckets_visited = nullptr) const;
  // The number of points inside `frustum`, counting stops at `limit` (a line-of-sight test
  // asks whether any point blocks a view: limit 1): min(points inside, max(limit, 1)).
  // Walks the tree of bucket groups and the buckets' octrees with their tight boxes; a box
  // inside the frustum counts all its points at once.
  int CountInside(const Frustum& frustum, int limit) const;
  // The same for the points inside `frustum` but not inside `excluded`: min(those points,
  // max(limit, 1)), in one walk that stops at the limit.
  int CountInsideExcept(const Frustum& frustum, const Frustum& excluded, int limit) const;
  // The points inside `frustum` as runs [begin, end) of positions in sorted_points(): together
  // exactly the points of Query (sorted_indices() maps a position to the point's index), in
  // another order. Boxes inside the frustum are taken whole, without a test per point.
  void InsideRuns(const Frustum& frustum, std::vector<std::pair<int, int>>* runs) const;
  // The points grouped by bucket (the order of the runs) and their indices.
  const std::vector<Eigen::Vector3d>& sorted_points() const { return sorted_points_; }
  const std::vector<int>& sorted_indices() const { return sorted_; }

  // The points inside `frustum` (built by Frustum::ForView for `camera` at the inverse of
  // `cam_from_world`), binned into the camera's window grid of `window_px` (window column
  // floor((u + 0.5) / window_px), clamped to the grid, and the same for rows): per window the
  // number of points and the sum of their depths along the optical axis. The same as
  // projecting every point of Query(frustum), but a group of points whose bounding box lies
  // inside the frustum and projects into one window is added at once (its count and the
  // depth of its coordinate sum, exact since depth is linear in the position), so the cost
  // grows with the number of groups crossing window borders rather than with the points.
  // `counts` and `depth_sums` must have one entry per window (row-major); returns the
  // number of points inside the frustum.
  int BinIntoWindows(const Frustum& frustum, const Rigid3d& cam_from_world, const Camera& camera,
                     int window_px, std::vector<int>* counts,
                     std::vector<double>* depth_sums) const;

  std::size_t point_count() const { return points_.size(); }
  std::size_t bucket_count() const { return buckets_.size(); }
  double bucket_size_m() const { return bucket_size_m_; }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

 private:
  struct Bucket {
    Eigen::Vector3i key;
    Eigen::Vector3d box_min, box_max;  // of the bucket's cell
    int begin = 0, end = 0;            // range in sorted_
    int root = -1;                     // its node in nodes_
  };
  // An octree inside each bucket: the node's points are the range [begin, end) of sorted_,
  // with their bounding box and coordinate sum; children are contiguous in nodes_.
  struct Node {
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero(),
                    sum = Eigen::Vector3d::Zero();
    int begin = 0, end = 0;
    int first_child = -1, child_count = 0;
  };
  void BuildNodes(int node, int depth, const std::vector<std::uint32_t>& codes);
  void BuildGroups();
  // Below: `mask` holds the frustum planes a box still has to be tested against (bit i:
  // plane i); the others hold it wholly.
  bool CountNode(int node, const Frustum& frustum, std::int64_t mask, int limit, int* count) const;
  bool CountGroup(int group, const Frustum& frustum, std::int64_t mask, int limit,
                  int* count) const;
  bool CountNodeExcept(int node, const Frustum& frustum, std::int64_t mask, const Frustum& excluded,
                       std::int64_t excluded_mask, int limit, int* count) const;
  bool CountGroupExcept(int group, const Frustum& frustum, std::int64_t mask,
                        const Frustum& excluded, std::int64_t excluded_mask, int limit,
                        int* count) const;
  void RunsOfNode(int node, const Frustum& frustum, std::int64_t mask,
                  std::vector<std::pair<int, int>>* runs) const;
  void RunsOfGroup(int group, const Frustum& frustum, std::int64_t mask,
                   std::vector<std::pair<int, int>>* runs) const;
  // Calls visit(point index) for the points inside `frustum` until it returns false;
  // returns the number of buckets tested point by point.
  template <class Visit>
  int VisitInside(const Frustum& frustum, const Visit& visit) const;
  template <class Bin>
  void BinNode(int node, const Frustum& frustum, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
               const Bin& bin, std::vector<int>* counts, std::vector<double>* depth_sums,
               int* inside) const;
  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<int> sorted_;                     // point indices grouped by bucket
  std::vector<Eigen::Vector3d> sorted_points_;  // the same points, contiguous per bucket
  std::vector<Bucket> buckets_;
  // Coarse grid of super-buckets (groups of buckets) so that a query over a large map skips
  // whole regions with one box test.
  struct Block {
    Eigen::Vector3d box_min, box_max;
    std::vector<int> buckets;
  };
  std::vector<Block> blocks_;
  // A tree over the buckets for CountInside and InsideRuns: the bucket roots in Morton order
  // of their keys, grouped by kGroupFanout into groups with tight boxes, and so on up to one
  // group (top_group_). A group's children are groups_[begin, end) or, with over_roots,
  // group_roots_[begin, end) (nodes_ indices).
  struct Group {
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
    int count = 0;
    int begin = 0, end = 0;
    bool over_roots = false;
  };
  std::vector<Group> groups_;
  std::vector<int> group_roots_;
  int top_group_ = -1;
  double bucket_size_m_ = 2.0;
};

// Reference for tests: every point inside `frustum`, tested one by one.
std::vector<int> BruteForceFrustumQuery(const std::vector<Eigen::Vector3d>& points,
                                        const Frustum& frustum);

}  // namespace viewseq
