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
}

std::vector<int> BucketIndex::Query(const Frustum& frustum, int* buckets_visited) const {
  std::vector<int> result;
  int visited = 0;
  for (const Block& block : blocks_) {
    if (!frustum.MayIntersectBox(block.box_min, block.box_max)) continue;
    for (int b : block.buckets) {
      const Bucket& bucket = buckets_[b];
      if (!frustum.MayIntersectBox(bucket.box_min, bucket.box_max)) continue;
      ++visited;
      for (int i = bucket.begin; i < bucket.end; ++i) {
        if (frustum.Contains(sorted_points_[i])) result.push_back(sorted_[i]);
      }
    }
  }
  if (buckets_visited) *buckets_visited = visited;
  return result;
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
