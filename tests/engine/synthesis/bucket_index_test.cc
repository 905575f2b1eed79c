#include "engine/synthesis/bucket_index.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"

namespace viewseq {
namespace {

TEST(BucketIndex, ReturnsExactlyTheBruteForceFrustumPoints) {
  Rng rng = MakeRng(DefaultSeed(), 11);
  std::uniform_real_distribution<double> xy(-60, 60), z(-1, 15), unit(0, 1);
  std::vector<Eigen::Vector3d> points(30000);
  for (auto& p : points) p = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
  const Camera camera = Camera::PinholeFromHfov(640, 480, 70);
  for (double bucket : {0.7, 2.0, 5.0}) {
    const BucketIndex index(points, bucket);
    EXPECT_EQ(index.point_count(), points.size());
    long long total = 0, visited_total = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(xy(rng), xy(rng), 1.2),
                                                   2 * kPi * unit(rng), 0.3 * (unit(rng) - 0.5));
      // The whole view and a few windows, with random near / far limits.
      std::vector<Frustum> frustums = {Frustum::ForView(camera, pose, 0.5, 80.0)};
      for (int w = 0; w < 4; ++w) {
        const cv::Rect rect(static_cast<int>(unit(rng) * 600), static_cast<int>(unit(rng) * 440),
                            32, 32);
        frustums.push_back(
            Frustum::ForWindow(camera, pose, rect, 0.2 + unit(rng), 20 + 100 * unit(rng)));
      }
      for (const Frustum& f : frustums) {
        int visited = 0;
        std::vector<int> fast = index.Query(f, &visited);
        std::vector<int> slow = BruteForceFrustumQuery(points, f);
        std::sort(fast.begin(), fast.end());
        ASSERT_EQ(fast, slow) << "bucket " << bucket << " trial " << trial;
        total += static_cast<long long>(slow.size());
        visited_total += visited;
      }
    }
    EXPECT_GT(total, 1000);  // the test must exercise non-trivial answers
    // The index skips most buckets.
    EXPECT_LT(visited_total, 20LL * 5 * static_cast<long long>(index.bucket_count()) / 2);
  }
}

// 20 000 points spread over an 80 m square up to 15 m high, and pairs of poses: a view and
// another up to 3 m beside it, turned by up to 0.15 rad (the line-of-sight tests' pyramids).
struct TwoViewScene {
  explicit TwoViewScene(std::uint64_t stream) : rng(MakeRng(DefaultSeed(), stream)) {
    points.resize(20000);
    for (auto& p : points) p = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
  }
  std::pair<Rigid3d, Rigid3d> NextPoses() {
    const Rigid3d pose =
        WorldFromCamFromHeading(Eigen::Vector3d(xy(rng), xy(rng), 1.2), 2 * kPi * Unit(), 0.0);
    const Rigid3d beside =
        WorldFromCamFromHeading(pose.translation + Eigen::Vector3d(3 * Unit(), 3 * Unit(), 0),
                                HeadingOfCamera(pose) + 0.3 * (Unit() - 0.5), 0.0);
    return {pose, beside};
  }
  double Unit() { return unit(rng); }
  Rng rng;
  std::uniform_real_distribution<double> xy{-40, 40}, z{-1, 15}, unit{0, 1};
  std::vector<Eigen::Vector3d> points;
};

// CountInsideExcept (the line-of-sight test without the points the new view itself sees):
// the points of one frustum outside another, point by point, up to the limit.
TEST(BucketIndex, CountInsideExceptEqualsCountingPointByPoint) {
  TwoViewScene scene(12);
  const std::vector<Eigen::Vector3d>& points = scene.points;
  const Camera camera = Camera::PinholeFromHfov(640, 480, 70);
  const BucketIndex index(points, 2.0);
  long long counted = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto [pose, beside] = scene.NextPoses();
    const Frustum a = Frustum::ForView(camera, pose, 0.5, 40.0);
    const Frustum b = Frustum::ForView(camera, beside, 0.5, 10 + 30 * scene.Unit());
    int outside_b = 0;
    for (const Eigen::Vector3d& p : points) outside_b += a.Contains(p) && !b.Contains(p);
    for (int limit : {1, 5, 100, 1 << 30}) {
      ASSERT_EQ(index.CountInsideExcept(a, b, limit), std::min(outside_b, limit))
          << "trial " << trial << " limit " << limit;
    }
    counted += outside_b;
  }
  EXPECT_GT(counted, 1000);  // non-trivial answers
}

// Frustum bounds (a box holding the volume) change no answer of the walks; a box that cuts
// the volume does (so the walks do use them).
TEST(BucketIndex, FrustumBoundsLeaveEveryCountAsItWas) {
  TwoViewScene scene(13);
  const Camera camera = Camera::PinholeFromHfov(640, 480, 70);
  const BucketIndex index(scene.points, 2.0);
  // The box of the view frustum's eight vertices (the image's outer pixel edges at near, far).
  auto bounded = [&](const Rigid3d& pose, double near_m, double far_m, double shrink) {
    Frustum f = Frustum::ForView(camera, pose, near_m, far_m);
    f.has_bounds = true;
    f.bounds_min = Eigen::Vector3d::Constant(1e300);
    f.bounds_max = -f.bounds_min;
    for (double u : {-0.5, camera.width() - 0.5}) {
      for (double v : {-0.5, camera.height() - 0.5}) {
        for (double depth : {near_m, far_m}) {
          const Eigen::Vector3d ray((u - camera.cx()) / camera.fx(),
                                    (v - camera.cy()) / camera.fy(), 1.0);
          const Eigen::Vector3d vertex = pose * (depth * ray);
          f.bounds_min = f.bounds_min.cwiseMin(vertex);
          f.bounds_max = f.bounds_max.cwiseMax(vertex);
        }
      }
    }
    const Eigen::Vector3d centre = 0.5 * (f.bounds_min + f.bounds_max);
    const Eigen::Vector3d half = 0.5 * (f.bounds_max - f.bounds_min) * shrink;
    f.bounds_min = centre - half - Eigen::Vector3d::Constant(1e-6);
    f.bounds_max = centre + half + Eigen::Vector3d::Constant(1e-6);
    return f;
  };
  long long counted = 0, cut_differs = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto [pose, beside] = scene.NextPoses();
    const double far_b = 10 + 30 * scene.Unit();
    const Frustum a = Frustum::ForView(camera, pose, 0.5, 40.0);
    const Frustum b = Frustum::ForView(camera, beside, 0.5, far_b);
    const Frustum a_bounded = bounded(pose, 0.5, 40.0, 1.0);
    const Frustum b_bounded = bounded(beside, 0.5, far_b, 1.0);
    for (int limit : {1, 5, 100, 1 << 30}) {
      ASSERT_EQ(index.CountInside(a_bounded, limit), index.CountInside(a, limit)) << trial;
      ASSERT_EQ(index.CountInsideExcept(a_bounded, b_bounded, limit),
                index.CountInsideExcept(a, b, limit))
          << "trial " << trial << " limit " << limit;
    }
    std::vector<std::pair<int, int>> runs, runs_bounded;
    index.InsideRuns(a, &runs);
    index.InsideRuns(a_bounded, &runs_bounded);
    ASSERT_EQ(runs_bounded, runs) << trial;
    counted += index.CountInsideExcept(a, b, 1 << 30);
    cut_differs +=
        index.CountInside(bounded(pose, 0.5, 40.0, 0.5), 1 << 30) != index.CountInside(a, 1 << 30);
  }
  EXPECT_GT(counted, 1000);
  EXPECT_GT(cut_differs, 20);  // a box that cuts the volume is used by the walks
}

TEST(BucketIndex, WindowBinningEqualsProjectingEveryPoint) {
  // Dense clusters (walls of points) so that whole octree nodes fall into one window, and a
  // uniform spread: the grouped binning must give exactly the per-point counts.
  Rng rng = MakeRng(DefaultSeed(), 13);
  std::uniform_real_distribution<double> xy(-40, 40), z(0, 12), unit(0, 1);
  std::vector<Eigen::Vector3d> points;
  for (int wall = 0; wall < 40; ++wall) {
    const Eigen::Vector2d a(xy(rng), xy(rng));
    const Eigen::Vector2d d = Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5).normalized();
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector2d p = a + 15 * unit(rng) * d;
      points.emplace_back(p.x(), p.y(), z(rng));
    }
  }
  for (int i = 0; i < 20000; ++i) points.emplace_back(xy(rng), xy(rng), z(rng));
  const Camera camera = Camera::PinholeFromHfov(640, 480, 70);
  const int window_px = 32, cols = 20, rows = 15;
  const BucketIndex index(points, 2.0);
  long long grouped_points = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(xy(rng), xy(rng), 1.2),
                                                 2 * kPi * unit(rng), 0.2 * (unit(rng) - 0.5));
    const Frustum frustum = Frustum::ForView(camera, pose, 0.5, 200.0);
    const Rigid3d cam_from_world = pose.Inverse();
    std::vector<int> counts(cols * rows, 0), expected_counts(cols * rows, 0);
    std::vector<double> sums(cols * rows, 0.0), expected_sums(cols * rows, 0.0);
    const int inside =
        index.BinIntoWindows(frustum, cam_from_world, camera, window_px, &counts, &sums);
    const std::vector<int> slow = BruteForceFrustumQuery(points, frustum);
    for (int i : slow) {
      const Eigen::Vector3d p = cam_from_world * points[i];
      const double u = camera.fx() * p.x() / p.z() + camera.cx();
      const double v = camera.fy() * p.y() / p.z() + camera.cy();
      const int col = std::clamp(static_cast<int>(std::floor((u + 0.5) / window_px)), 0, cols - 1);
      const int row = std::clamp(static_cast<int>(std::floor((v + 0.5) / window_px)), 0, rows - 1);
      ++expected_counts[row * cols + col];
      expected_sums[row * cols + col] += p.z();
    }
    ASSERT_EQ(inside, static_cast<int>(slow.size())) << "trial " << trial;
    ASSERT_EQ(counts, expected_counts) << "trial " << trial;
    for (int w = 0; w < cols * rows; ++w) {
      EXPECT_NEAR(sums[w], expected_sums[w], 1e-6 * (1 + expected_sums[w])) << "window " << w;
    }
    grouped_points += inside;
  }
  EXPECT_GT(grouped_points, 100000);  // the views must see many points
  std::vector<int> wrong_size(3);
  std::vector<double> sums(cols * rows);
  EXPECT_THROW(index.BinIntoWindows(Frustum::ForView(camera, Rigid3d(), 0.5, 10), Rigid3d(), camera,
                                    window_px, &wrong_size, &sums),
               InputError);
}

TEST(BucketIndex, WindowFrustumMatchesProjection) {
  // A point is in a window's frustum exactly when it projects into the window's pixels.
  const Camera camera = Camera::PinholeFromHfov(320, 240, 70);
  const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(0, 0, 1.2), 0.3);
  const cv::Rect rect(64, 96, 32, 32);
  const Frustum f = Frustum::ForWindow(camera, pose, rect, 0.5, 50);
  Rng rng = MakeRng(DefaultSeed(), 12);
  std::uniform_real_distribution<double> d(-30, 30);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(d(rng), d(rng), d(rng) * 0.2 + 1);
    const Eigen::Vector3d pc = pose.Inverse() * p;
    const auto pixel = camera.Project(pc);
    const bool expected = pixel && pc.z() >= 0.5 && pc.z() <= 50 && pixel->x() >= rect.x - 0.5 &&
                          pixel->x() <= rect.x + rect.width - 0.5 && pixel->y() >= rect.y - 0.5 &&
                          pixel->y() <= rect.y + rect.height - 0.5;
    // Points within 1e-9 of a boundary may go either way.
    if (expected != f.Contains(p)) {
      ASSERT_TRUE(pixel.has_value());
      const double margin = std::min({std::abs(pixel->x() - (rect.x - 0.5)),
                                      std::abs(pixel->x() - (rect.x + rect.width - 0.5)),
                                      std::abs(pixel->y() - (rect.y - 0.5)),
                                      std::abs(pixel->y() - (rect.y + rect.height - 0.5))});
      EXPECT_LT(margin, 1e-6);
    }
    inside += expected;
  }
  EXPECT_GT(inside, 5);
}

}  // namespace
}  // namespace viewseq
