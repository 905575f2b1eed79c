#include "engine/synthesis/bucket_index.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "engine/core/error.h"

namespace viewseq {
namespace {

// Buckets per edge of a block (the coarse level of the index).
constexpr int kBlockEdge = 8;
// Octree levels inside a bucket (2^5 = 32 cells per edge at the finest), and the most points
// a node holds before it is split.
constexpr int kOctreeLevels = 5;
constexpr int kLeafPoints = 8;
// Children per group of the tree over the buckets.
constexpr int kGroupFanout = 8;

// Cell code of a point inside its bucket: the bits of the three cell coordinates interleaved
// from the coarsest level down, so that each octree node is a contiguous range of codes.
std::uint32_t MortonCode(const Eigen::Vector3d& p, const Eigen::Vector3d& bucket_min,
                         double bucket_size) {
  constexpr int cells = 1 << kOctreeLevels;
  int c[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<int>((p[a] - bucket_min[a]) / bucket_size * cells), 0, cells - 1);
  }
  std::uint32_t code = 0;
  for (int bit = kOctreeLevels - 1; bit >= 0; --bit) {
    code =
        (code << 3) | (((c[0] >> bit) & 1) << 2) | (((c[1] >> bit) & 1) << 1) | ((c[2] >> bit) & 1);
  }
  return code;
}

Eigen::Vector4d PlaneInWorld(const Rigid3d& world_from_cam, const Eigen::Vector3d& normal_in_cam,
                             double offset) {
  // n_c . p_c + d >= 0 with p_c = R^T (p_w - t): (R n_c) . p_w - (R n_c) . t + d >= 0.
  const Eigen::Vector3d n = world_from_cam.rotation * normal_in_cam;
  return Eigen::Vector4d(n.x(), n.y(), n.z(), offset - n.dot(world_from_cam.translation));
}

Eigen::Vector3i KeyOf(const Eigen::Vector3d& p, double size) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / size)),
                         static_cast<int>(std::floor(p.y() / size)),
                         static_cast<int>(std::floor(p.z() / size)));
}

int FloorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

Frustum Frustum::ForWindow(const Camera& camera, const Rigid3d& world_from_cam,
                           const cv::Rect& rect, double near_m, double far_m) {
  const double x0 = rect.x - 0.5, x1 = rect.x + rect.width - 0.5;
  const double y0 = rect.y - 0.5, y1 = rect.y + rect.height - 0.5;
  auto ray = [&](double u, double v) {
    return Eigen::Vector3d((u - camera.cx()) / camera.fx(), (v - camera.cy()) / camera.fy(), 1.0);
  };
  // Corners clockwise in the image (x right, y down): top-left, top-right, bottom-right,
  // bottom-left. The cross product of consecutive corner rays points inwards.
  const Eigen::Vector3d corners[4] = {ray(x0, y0), ray(x1, y0), ray(x1, y1), ray(x0, y1)};
  const Eigen::Vector3d centre = ray(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  Frustum frustum;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d n = corners[i].cross(corners[(i + 1) % 4]);
    if (n.dot(centre) < 0) n = -n;
    frustum.planes.push_back(PlaneInWorld(world_from_cam, n.normalized(), 0.0));
  }
  frustum.planes.push_back(PlaneInWorld(world_from_cam, Eigen::Vector3d::UnitZ(), -near_m));
  frustum.planes.push_back(PlaneInWorld(world_from_cam, -Eigen::Vector3d::UnitZ(), far_m));
  return frustum;
}

Frustum Frustum::ForView(const Camera& camera, const Rigid3d& world_from_cam, double near_m,
                         double far_m) {
  return ForWindow(camera, world_from_cam, cv::Rect(0, 0, camera.width(), camera.height()), near_m,
                   far_m);
}

bool Frustum::Contains(const Eigen::Vector3d& point) const {
  for (const Eigen::Vector4d& plane : planes) {
    if (plane.head<3>().dot(point) + plane.w() < 0) return false;
  }
  return true;
}

bool Frustum::MayIntersectBox(const Eigen::Vector3d& box_min,
                              const Eigen::Vector3d& box_max) const {
  for (const Eigen::Vector4d& plane : planes) {
    // The box corner farthest along the plane normal.
    const Eigen::Vector3d corner(plane.x() >= 0 ? box_max.x() : box_min.x(),
                                 plane.y() >= 0 ? box_max.y() : box_min.y(),
                                 plane.z() >= 0 ? box_max.z() : box_min.z());
    if (plane.head<3>().dot(corner) + plane.w() < 0) return false;
  }
  return true;
}

BucketIndex::BucketIndex(const std::vector<Eigen::Vector3d>& points, double bucket_size_m)
    : points_(points), bucket_size_m_(bucket_size_m) {
  if (!(bucket_size_m > 0) || !std::isfinite(bucket_size_m)) {
    throw InputError("bucket index: bucket size must be a positive number");
  }
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!points_[i].allFinite()) {
      throw InputError("bucket index: map point " + std::to_string(i) + " is not finite");
    }
  }
  std::vector<std::pair<std::tuple<int, int, int>, int>> keyed(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Eigen::Vector3i k = KeyOf(points_[i], bucket_size_m_);
    keyed[i] = {{k.x(), k.y(), k.z()}, static_cast<int>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  sorted_.resize(keyed.size());
  sorted_points_.resize(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      Bucket bucket;
      const auto& [x, y, z] = keyed[i].first;
      bucket.key = Eigen::Vector3i(x, y, z);
      bucket.box_min = bucket.key.cast<double>() * bucket_size_m_;
      bucket.box_max = bucket.box_min + Eigen::Vector3d::Constant(bucket_size_m_);
      bucket.begin = static_cast<int>(i);
      buckets_.push_back(bucket);
    }
    buckets_.back().end = static_cast<int>(i) + 1;
    sorted_[i] = keyed[i].second;
    sorted_points_[i] = points_[keyed[i].second];
  }
  // Each bucket's points in cell-code order, and its octree.
  std::vector<std::uint32_t> codes(sorted_.size());
  std::vector<std::pair<std::uint32_t, int>> order;
  for (Bucket& bucket : buckets_) {
    order.clear();
    for (int i = bucket.begin; i < bucket.end; ++i) {
      order.push_back({MortonCode(sorted_points_[i], bucket.box_min, bucket_size_m_), sorted_[i]});
    }
    std::sort(order.begin(), order.end());
    for (int i = bucket.begin; i < bucket.end; ++i) {
      const auto& [code, index] = order[static_cast<std::size_t>(i - bucket.begin)];
      codes[i] = code;
      sorted_[i] = index;
      sorted_points_[i] = points_[index];
    }
    Node root;
    root.begin = bucket.begin;
    root.end = bucket.end;
    bucket.root = static_cast<int>(nodes_.size());
    nodes_.push_back(root);
    BuildNodes(bucket.root, 0, codes);
  }
  std::map<std::tuple<int, int, int>, int> block_of;
  for (std::size_t b = 0; b < buckets_.size(); ++b) {
    const Eigen::Vector3i& k = buckets_[b].key;
    const std::tuple<int, int, int> key(FloorDiv(k.x(), kBlockEdge), FloorDiv(k.y(), kBlockEdge),
                                        FloorDiv(k.z(), kBlockEdge));
    auto [it, inserted] = block_of.emplace(key, static_cast<int>(blocks_.size()));
    if (inserted) {
      Block block;
      const Eigen::Vector3d corner(std::get<0>(key), std::get<1>(key), std::get<2>(key));
      block.box_min = corner * kBlockEdge * bucket_size_m_;
      block.box_max = block.box_min + Eigen::Vector3d::Constant(kBlockEdge * bucket_size_m_);
      blocks_.push_back(block);
    }
    blocks_[it->second].buckets.push_back(static_cast<int>(b));
  }
  BuildGroups();
}

void BucketIndex::BuildGroups() {
  if (buckets_.empty()) return;
  Eigen::Vector3i key_min = buckets_.front().key;
  for (const Bucket& b : buckets_) key_min = key_min.cwiseMin(b.key);
  std::vector<std::pair<std::uint64_t, int>> order;
  order.reserve(buckets_.size());
  for (const Bucket& b : buckets_) {
    const Eigen::Vector3i k = b.key - key_min;
    std::uint64_t code = 0;
    for (int bit = 20; bit >= 0; --bit) {
      for (int a = 0; a < 3; ++a) {
        code = (code << 1) | static_cast<std::uint64_t>((static_cast<unsigned>(k[a]) >> bit) & 1u);
      }
    }
    order.push_back({code, b.root});
  }
  std::sort(order.begin(), order.end());
  for (const auto& entry : order) group_roots_.push_back(entry.second);
  // The lowest level over the roots, then levels over groups until one is left.
  int level_begin = 0;
  for (std::size_t i = 0; i < group_roots_.size(); i += kGroupFanout) {
    Group g;
    g.over_roots = true;
    g.begin = static_cast<int>(i);
    g.end = static_cast<int>(std::min(group_roots_.size(), i + kGroupFanout));
    g.box_min = nodes_[group_roots_[i]].box_min;
    g.box_max = nodes_[group_roots_[i]].box_max;
    for (int c = g.begin; c < g.end; ++c) {
      const Node& n = nodes_[group_roots_[c]];
      g.box_min = g.box_min.cwiseMin(n.box_min);
      g.box_max = g.box_max.cwiseMax(n.box_max);
      g.count += n.end - n.begin;
    }
    groups_.push_back(g);
  }
  int level_end = static_cast<int>(groups_.size());
  while (level_end - level_begin > 1) {
    for (int i = level_begin; i < level_end; i += kGroupFanout) {
      Group g;
      g.begin = i;
      g.end = std::min(level_end, i + kGroupFanout);
      g.box_min = groups_[i].box_min;
      g.box_max = groups_[i].box_max;
      for (int c = g.begin; c < g.end; ++c) {
        g.box_min = g.box_min.cwiseMin(groups_[c].box_min);
        g.box_max = g.box_max.cwiseMax(groups_[c].box_max);
        g.count += groups_[c].count;
      }
      groups_.push_back(g);
    }
    level_begin = level_end;
    level_end = static_cast<int>(groups_.size());
  }
  top_group_ = static_cast<int>(groups_.size()) - 1;
}

void BucketIndex::BuildNodes(int node, int depth, const std::vector<std::uint32_t>& codes) {
  {
    Node& n = nodes_[node];
    n.box_min = n.box_max = sorted_points_[n.begin];
    n.sum.setZero();
    for (int i = n.begin; i < n.end; ++i) {
      n.box_min = n.box_min.cwiseMin(sorted_points_[i]);
      n.box_max = n.box_max.cwiseMax(sorted_points_[i]);
      n.sum += sorted_points_[i];
    }
    if (n.end - n.begin <= kLeafPoints || depth == kOctreeLevels) return;
  }
  const int shift = 3 * (kOctreeLevels - 1 - depth);
  const int first = static_cast<int>(nodes_.size());
  const int begin = nodes_[node].begin, end = nodes_[node].end;
  for (int i = begin; i < end;) {
    const std::uint32_t octant = (codes[i] >> shift) & 7u;
    int j = i + 1;
    while (j < end && ((codes[j] >> shift) & 7u) == octant) ++j;
    Node child;
    child.begin = i;
    child.end = j;
    nodes_.push_back(child);
    i = j;
  }
  const int count = static_cast<int>(nodes_.size()) - first;
  nodes_[node].first_child = first;
  nodes_[node].child_count = count;
  for (int c = 0; c < count; ++c) BuildNodes(first + c, depth + 1, codes);
}

namespace {

// Window of a pixel position, as the synthesis bins points.
struct WindowBinner {
  double fx, fy, cx, cy;
  int window_px, cols, rows;
  int Of(const Eigen::Vector3d& p) const {
    const double u = fx * p.x() / p.z() + cx, v = fy * p.y() / p.z() + cy;
    const int col = std::clamp(static_cast<int>(std::floor((u + 0.5) / window_px)), 0, cols - 1);
    const int row = std::clamp(static_cast<int>(std::floor((v + 0.5) / window_px)), 0, rows - 1);
    return row * cols + col;
  }
};

bool BoxInside(const Frustum& frustum, const Eigen::Vector3d& box_min,
               const Eigen::Vector3d& box_max) {
  for (const Eigen::Vector4d& plane : frustum.planes) {
    // The box corner least far along the plane normal.
    const Eigen::Vector3d corner(plane.x() >= 0 ? box_min.x() : box_max.x(),
                                 plane.y() >= 0 ? box_min.y() : box_max.y(),
                                 plane.z() >= 0 ? box_min.z() : box_max.z());
    if (plane.head<3>().dot(corner) + plane.w() < 0) return false;
  }
  return true;
}

}  // namespace

template <class Bin>
void BucketIndex::BinNode(int node, const Frustum& frustum, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& t, const Bin& bin, std::vector<int>* counts,
                          std::vector<double>* depth_sums, int* inside) const {
  const Node& n = nodes_[node];
  if (!frustum.MayIntersectBox(n.box_min, n.box_max)) return;
  const int count = n.end - n.begin;
  if (count > 1 && BoxInside(frustum, n.box_min, n.box_max)) {
    // Inside the frustum (so in front of the camera): one window when all corners are.
    int window = -1;
    bool one = true;
    for (int c = 0; c < 8 && one; ++c) {
      const Eigen::Vector3d corner((c & 1) ? n.box_max.x() : n.box_min.x(),
                                   (c & 2) ? n.box_max.y() : n.box_min.y(),
                                   (c & 4) ? n.box_max.z() : n.box_min.z());
      const int w = bin.Of(R * corner + t);
      if (window < 0) window = w;
      one = w == window;
    }
    if (one) {
      (*counts)[window] += count;
      (*depth_sums)[window] += R.row(2).dot(n.sum) + count * t.z();
      *inside += count;
      return;
    }
  }
  if (n.first_child < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      const Eigen::Vector3d& p = sorted_points_[i];
      if (!frustum.Contains(p)) continue;
      const Eigen::Vector3d pc = R * p + t;
      const int w = bin.Of(pc);
      ++(*counts)[w];
      (*depth_sums)[w] += pc.z();
      ++*inside;
    }
    return;
  }
  for (int c = 0; c < n.child_count; ++c) {
    BinNode(n.first_child + c, frustum, R, t, bin, counts, depth_sums, inside);
  }
}

int BucketIndex::BinIntoWindows(const Frustum& frustum, const Rigid3d& cam_from_world,
                                const Camera& camera, int window_px, std::vector<int>* counts,
                                std::vector<double>* depth_sums) const {
  const WindowBinner bin{camera.fx(),
                         camera.fy(),
                         camera.cx(),
                         camera.cy(),
                         window_px,
                         (camera.width() + window_px - 1) / window_px,
                         (camera.height() + window_px - 1) / window_px};
  const std::size_t windows = static_cast<std::size_t>(bin.cols) * bin.rows;
  if (counts->size() != windows || depth_sums->size() != windows) {
    throw InputError("bucket index: window binning needs one count and depth sum per window");
  }
  const Eigen::Matrix3d R = cam_from_world.RotationMatrix();
  const Eigen::Vector3d& t = cam_from_world.translation;
  int inside = 0;
  for (const Block& block : blocks_) {
    if (!frustum.MayIntersectBox(block.box_min, block.box_max)) continue;
    for (int b : block.buckets) {
      BinNode(buckets_[b].root, frustum, R, t, bin, counts, depth_sums, &inside);
    }
  }
  return inside;
}

template <class Visit>
int BucketIndex::VisitInside(const Frustum& frustum, const Visit& visit) const {
  int visited = 0;
  for (const Block& block : blocks_) {
    if (!frustum.MayIntersectBox(block.box_min, block.box_max)) continue;
    for (int b : block.buckets) {
      const Bucket& bucket = buckets_[b];
      if (!frustum.MayIntersectBox(bucket.box_min, bucket.box_max)) continue;
      ++visited;
      for (int i = bucket.begin; i < bucket.end; ++i) {
        if (frustum.Contains(sorted_points_[i]) && !visit(sorted_[i])) return visited;
      }
    }
  }
  return visited;
}

std::vector<int> BucketIndex::Query(const Frustum& frustum, int* buckets_visited) const {
  std::vector<int> result;
  const int visited = VisitInside(frustum, [&](int i) {
    result.push_back(i);
    return true;
  });
  if (buckets_visited) *buckets_visited = visited;
  return result;
}

namespace {

// The planes of `frustum` among `mask` (bit i: plane i) that the box is not wholly inside, or
// -1 when it lies wholly outside one of them or outside the frustum's bounds (a box already
// wholly inside, mask 0, stays so): the box corner farthest along a plane's normal
// decides as in Frustum::MayIntersectBox, the least far one as in BoxInside. A box inside a
// plane has every point in it (and every box of a subset of them) inside it too, also in
// floating point (the same evaluation, rounding is monotonic), so its children test only the
// planes left.
std::int64_t Classify(const Frustum& frustum, const Eigen::Vector3d& box_min,
                      const Eigen::Vector3d& box_max, std::int64_t mask) {
  if (frustum.has_bounds && mask != 0 &&
      (box_max.x() < frustum.bounds_min.x() || box_min.x() > frustum.bounds_max.x() ||
       box_max.y() < frustum.bounds_min.y() || box_min.y() > frustum.bounds_max.y() ||
       box_max.z() < frustum.bounds_min.z() || box_min.z() > frustum.bounds_max.z())) {
    return -1;
  }
  for (std::size_t i = 0; i < frustum.planes.size(); ++i) {
    if (!((mask >> i) & 1)) continue;
    const Eigen::Vector4d& plane = frustum.planes[i];
    const Eigen::Vector3d far(plane.x() >= 0 ? box_max.x() : box_min.x(),
                              plane.y() >= 0 ? box_max.y() : box_min.y(),
                              plane.z() >= 0 ? box_max.z() : box_min.z());
    if (plane.head<3>().dot(far) + plane.w() < 0) return -1;
    const Eigen::Vector3d near(plane.x() >= 0 ? box_min.x() : box_max.x(),
                               plane.y() >= 0 ? box_min.y() : box_max.y(),
                               plane.z() >= 0 ? box_min.z() : box_max.z());
    if (!(plane.head<3>().dot(near) + plane.w() < 0)) mask &= ~(std::int64_t{1} << i);
  }
  return mask;
}

// Frustum::Contains for the planes of `mask` (the point lies inside the others).
bool ContainsMasked(const Frustum& frustum, const Eigen::Vector3d& point, std::int64_t mask) {
  for (std::size_t i = 0; i < frustum.planes.size(); ++i) {
    if (!((mask >> i) & 1)) continue;
    const Eigen::Vector4d& plane = frustum.planes[i];
    if (plane.head<3>().dot(point) + plane.w() < 0) return false;
  }
  return true;
}

std::int64_t AllPlanes(const Frustum& frustum) {
  if (frustum.planes.size() > 62) throw InputError("bucket index: a frustum of over 62 planes");
  return (std::int64_t{1} << frustum.planes.size()) - 1;
}

void AddRun(int begin, int end, std::vector<std::pair<int, int>>* runs) {
  if (!runs->empty() && runs->back().second == begin) {
    runs->back().second = end;
  } else {
    runs->push_back({begin, end});
  }
}

}  // namespace

// Returns false when counting stops (count reached limit).
bool BucketIndex::CountNode(int node, const Frustum& frustum, std::int64_t mask, int limit,
                            int* count) const {
  const Node& n = nodes_[node];
  mask = Classify(frustum, n.box_min, n.box_max, mask);
  if (mask < 0) return true;
  if (mask == 0) {
    *count += n.end - n.begin;
    return *count < limit;
  }
  if (n.first_child < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      if (ContainsMasked(frustum, sorted_points_[i], mask) && ++*count >= limit) return false;
    }
    return true;
  }
  for (int c = 0; c < n.child_count; ++c) {
    if (!CountNode(n.first_child + c, frustum, mask, limit, count)) return false;
  }
  return true;
}

bool BucketIndex::CountGroup(int group, const Frustum& frustum, std::int64_t mask, int limit,
                             int* count) const {
  const Group& g = groups_[group];
  mask = Classify(frustum, g.box_min, g.box_max, mask);
  if (mask < 0) return true;
  if (mask == 0) {
    *count += g.count;
    return *count < limit;
  }
  for (int c = g.begin; c < g.end; ++c) {
    if (g.over_roots ? !CountNode(group_roots_[c], frustum, mask, limit, count)
                     : !CountGroup(c, frustum, mask, limit, count)) {
      return false;
    }
  }
  return true;
}

int BucketIndex::CountInside(const Frustum& frustum, int limit) const {
  // As counting point by point up to the limit: at least the first point found counts.
  limit = std::max(limit, 1);
  int count = 0;
  if (top_group_ >= 0) CountGroup(top_group_, frustum, AllPlanes(frustum), limit, &count);
  return std::min(count, limit);
}

bool BucketIndex::CountNodeExcept(int node, const Frustum& frustum, std::int64_t mask,
                                  const Frustum& excluded, std::int64_t excluded_mask, int limit,
                                  int* count) const {
  const Node& n = nodes_[node];
  mask = Classify(frustum, n.box_min, n.box_max, mask);
  if (mask < 0) return true;
  excluded_mask = Classify(excluded, n.box_min, n.box_max, excluded_mask);
  if (excluded_mask == 0) return true;  // wholly inside the excluded region
  if (excluded_mask < 0) return CountNode(node, frustum, mask, limit, count);
  if (n.first_child < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      const Eigen::Vector3d& p = sorted_points_[i];
      if (ContainsMasked(frustum, p, mask) && !ContainsMasked(excluded, p, excluded_mask) &&
          ++*count >= limit) {
        return false;
      }
    }
    return true;
  }
  for (int c = 0; c < n.child_count; ++c) {
    if (!CountNodeExcept(n.first_child + c, frustum, mask, excluded, excluded_mask, limit, count)) {
      return false;
    }
  }
  return true;
}

bool BucketIndex::CountGroupExcept(int group, const Frustum& frustum, std::int64_t mask,
                                   const Frustum& excluded, std::int64_t excluded_mask, int limit,
                                   int* count) const {
  const Group& g = groups_[group];
  mask = Classify(frustum, g.box_min, g.box_max, mask);
  if (mask < 0) return true;
  excluded_mask = Classify(excluded, g.box_min, g.box_max, excluded_mask);
  if (excluded_mask == 0) return true;
  if (excluded_mask < 0) return CountGroup(group, frustum, mask, limit, count);
  for (int c = g.begin; c < g.end; ++c) {
    if (g.over_roots ? !CountNodeExcept(group_roots_[c], frustum, mask, excluded, excluded_mask,
                                        limit, count)
                     : !CountGroupExcept(c, frustum, mask, excluded, excluded_mask, limit, count)) {
      return false;
    }
  }
  return true;
}

int BucketIndex::CountInsideExcept(const Frustum& frustum, const Frustum& excluded,
                                   int limit) const {
  limit = std::max(limit, 1);
  int count = 0;
  if (top_group_ >= 0) {
    CountGroupExcept(top_group_, frustum, AllPlanes(frustum), excluded, AllPlanes(excluded), limit,
                     &count);
  }
  return std::min(count, limit);
}

void BucketIndex::RunsOfNode(int node, const Frustum& frustum, std::int64_t mask,
                             std::vector<std::pair<int, int>>* runs) const {
  const Node& n = nodes_[node];
  mask = Classify(frustum, n.box_min, n.box_max, mask);
  if (mask < 0) return;
  if (mask == 0) {
    AddRun(n.begin, n.end, runs);
    return;
  }
  if (n.first_child < 0) {
    for (int i = n.begin; i < n.end; ++i) {
      if (ContainsMasked(frustum, sorted_points_[i], mask)) AddRun(i, i + 1, runs);
    }
    return;
  }
  for (int c = 0; c < n.child_count; ++c) RunsOfNode(n.first_child + c, frustum, mask, runs);
}

void BucketIndex::RunsOfGroup(int group, const Frustum& frustum, std::int64_t mask,
                              std::vector<std::pair<int, int>>* runs) const {
  const Group& g = groups_[group];
  if (mask != 0) {
    mask = Classify(frustum, g.box_min, g.box_max, mask);
    if (mask < 0) return;
  }
  for (int c = g.begin; c < g.end; ++c) {
    if (!g.over_roots) {
      RunsOfGroup(c, frustum, mask, runs);
    } else if (mask == 0) {
      const Node& n = nodes_[group_roots_[c]];
      AddRun(n.begin, n.end, runs);
    } else {
      RunsOfNode(group_roots_[c], frustum, mask, runs);
    }
  }
}

void BucketIndex::InsideRuns(const Frustum& frustum, std::vector<std::pair<int, int>>* runs) const {
  runs->clear();
  if (top_group_ >= 0) RunsOfGroup(top_group_, frustum, AllPlanes(frustum), runs);
}

std::vector<int> BruteForceFrustumQuery(const std::vector<Eigen::Vector3d>& points,
                                        const Frustum& frustum) {
  std::vector<int> result;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (frustum.Contains(points[i])) result.push_back(static_cast<int>(i));
  }
  return result;
}

}  // namespace viewseq
