#include "engine/synthesis/window_front.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "engine/core/rng.h"

namespace viewseq::synthesis_detail {
namespace {

// Facades, crowns in front of them, ground points and a uniform spread; half of the scene on a
// 5 cm lattice so that axis-aligned views see many equal depths.
std::vector<Eigen::Vector3d> FrontScene(std::uint64_t stream) {
  Rng rng = MakeRng(DefaultSeed(), stream);
  std::uniform_real_distribution<double> xy(-40, 40), z(0, 12), unit(0, 1);
  std::vector<Eigen::Vector3d> points;
  for (int wall = 0; wall < 30; ++wall) {
    const Eigen::Vector2d a(xy(rng), xy(rng));
    const Eigen::Vector2d d = Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5).normalized();
    for (int i = 0; i < 3000; ++i) {
      const Eigen::Vector2d p = a + 15 * unit(rng) * d;
      points.emplace_back(p.x(), p.y(), z(rng));
    }
  }
  for (int crown = 0; crown < 60; ++crown) {
    const Eigen::Vector3d c(xy(rng), xy(rng), 3 + 3 * unit(rng));
    for (int i = 0; i < 300; ++i) {
      points.push_back(c +
                       1.5 * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5));
    }
  }
  for (int i = 0; i < 20000; ++i) points.emplace_back(xy(rng), xy(rng), 0.3 * (unit(rng) - 0.5));
  for (int i = 0; i < 10000; ++i) points.emplace_back(xy(rng), xy(rng), z(rng));
  for (std::size_t i = 0; i < points.size(); i += 2) {
    points[i] = (points[i] * 20).array().round() / 20;
  }
  return points;
}

void ExpectSame(const WindowFronts& fast, const WindowFronts& slow, const std::string& what) {
  ASSERT_EQ(fast.points_in_view, slow.points_in_view) << what;
  ASSERT_EQ(fast.counts, slow.counts) << what;
  ASSERT_EQ(fast.on_ground, slow.on_ground) << what;
  ASSERT_EQ(fast.plane_depth.size(), slow.plane_depth.size()) << what;
  for (std::size_t w = 0; w < slow.plane_depth.size(); ++w) {
    if (std::isnan(slow.plane_depth[w])) {
      EXPECT_TRUE(std::isnan(fast.plane_depth[w])) << what << " window " << w;
    } else {
      EXPECT_EQ(fast.plane_depth[w], slow.plane_depth[w]) << what << " window " << w;
    }
  }
  // The kept front points: the same points per window (in another order).
  ASSERT_EQ(fast.front_begin, slow.front_begin) << what;
  auto sorted = [](const WindowFronts& f, std::size_t w) {
    std::vector<Eigen::Vector3f> p(f.front_points.begin() + f.front_begin[w],
                                   f.front_points.begin() + f.front_begin[w + 1]);
    std::sort(p.begin(), p.end(), [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
      return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
    });
    return p;
  };
  for (std::size_t w = 0; w + 1 < slow.front_begin.size(); ++w) {
    ASSERT_EQ(sorted(fast, w), sorted(slow, w)) << what << " window " << w;
  }
}

TEST(WindowFront, BinsGiveExactlyTheSortedFrontSurface) {
  const std::vector<Eigen::Vector3d> points = FrontScene(31);
  const BucketIndex index(points, 2.0);
  const Camera camera = Camera::PinholeFromHfov(640, 480, 70);
  Rng rng = MakeRng(DefaultSeed(), 32);
  std::uniform_real_distribution<double> xy(-40, 40), unit(0, 1);
  long long windows_with_points = 0, split_windows = 0, on_ground = 0, front_smaller = 0;
  for (int trial = 0; trial < 24; ++trial) {
    // Every fourth view axis-aligned (equal depths on the lattice).
    const double heading = trial % 4 == 0 ? 0.5 * kPi * (trial / 4 % 4) : 2 * kPi * unit(rng);
    const double pitch = trial % 4 == 0 ? 0.0 : 0.3 * (unit(rng) - 0.5);
    const Rigid3d pose =
        WorldFromCamFromHeading(Eigen::Vector3d(xy(rng), xy(rng), 1.2), heading, pitch);
    const Rigid3d cam_from_world = pose.Inverse();
    const Frustum frustum = Frustum::ForView(camera, pose, 0.5, 200.0);
    const Eigen::Matrix3d R = cam_from_world.RotationMatrix();
    for (double gap : {1.25, 1.01, 2.5, 1.0 + 1e-7}) {
      for (int min_points : {1, 3}) {
        FrontSurfaceSettings settings;
        settings.gap = gap;
        settings.min_points = min_points;
        settings.check_ground = true;
        settings.ground_normal = -(R * Eigen::Vector3d::UnitZ());
        settings.ground_distance = pose.translation.z();
        settings.keep_front_points = true;
        WindowFronts fast, slow;
        FrontSurfaces(index, frustum, cam_from_world, camera, 32, settings, &fast);
        FrontSurfacesBySorting(index, frustum, cam_from_world, camera, 32, settings, &slow);
        ExpectSame(fast, slow,
                   "trial " + std::to_string(trial) + " gap " + std::to_string(gap) +
                       " min points " + std::to_string(min_points));
        if (gap == 1.25 && min_points == 1) {
          for (std::size_t w = 0; w < slow.counts.size(); ++w) {
            windows_with_points += slow.counts[w] > 0;
            on_ground += slow.on_ground[w];
            const int kept = slow.front_begin[w + 1] - slow.front_begin[w];
            EXPECT_LE(kept, slow.counts[w]);
            front_smaller += kept > 0 && kept < slow.counts[w];
            if (kept == 0) continue;
            // The kept points are the front group: its median is the plane depth.
            std::vector<float> z;
            for (int i = slow.front_begin[w]; i < slow.front_begin[w + 1]; ++i) {
              z.push_back(slow.front_points[i].z());
            }
            std::sort(z.begin(), z.end());
            EXPECT_EQ(z[z.size() / 2], slow.plane_depth[w]) << "window " << w;
          }
        }
      }
    }
    // Windows whose front group is not all their points (the rule splits them).
    FrontSurfaceSettings settings;
    WindowFronts slow;
    FrontSurfacesBySorting(index, frustum, cam_from_world, camera, 32, settings, &slow);
    FrontSurfaceSettings all = settings;
    all.gap = 1e9;  // one group
    WindowFronts one;
    FrontSurfacesBySorting(index, frustum, cam_from_world, camera, 32, all, &one);
    for (std::size_t w = 0; w < slow.counts.size(); ++w) {
      split_windows += slow.counts[w] > 0 && slow.plane_depth[w] != one.plane_depth[w];
    }
  }
  // The test must exercise the rule: many windows, some split, some on the ground.
  EXPECT_GT(windows_with_points, 3000);
  EXPECT_GT(split_windows, 100);
  EXPECT_GT(on_ground, 100);
  EXPECT_GT(front_smaller, 100);  // kept front groups that leave points behind
}

TEST(WindowFront, FrontGroupOfSorted) {
  // Groups 1-1.2, 2-2.1 (a boundary 2 > 1.25 * 1.2), 5: the first group of a quarter.
  EXPECT_EQ(FrontGroupOfSorted({1.0f, 1.2f, 2.0f, 2.1f, 5.0f}, 1.25),
            (std::pair<std::size_t, std::size_t>(0, 2)));
  // A single near point is not a quarter of eight.
  EXPECT_EQ(FrontGroupOfSorted({1.0f, 3.0f, 3.1f, 3.2f, 3.3f, 3.4f, 3.5f, 3.6f}, 1.25),
            (std::pair<std::size_t, std::size_t>(1, 8)));
  // No group of a quarter: all.
  EXPECT_EQ(FrontGroupOfSorted({1.0f, 2.0f, 4.0f, 8.0f, 16.0f}, 1.25),
            (std::pair<std::size_t, std::size_t>(0, 5)));
}

TEST(WindowFront, CountAndRunsEqualBruteForce) {
  const std::vector<Eigen::Vector3d> points = FrontScene(33);
  const Camera camera = Camera::PinholeFromHfov(640, 480, 70);
  Rng rng = MakeRng(DefaultSeed(), 34);
  std::uniform_real_distribution<double> xy(-40, 40), unit(0, 1);
  for (double bucket : {0.7, 2.0, 5.0}) {
    const BucketIndex index(points, bucket);
    int nonzero = 0, limited = 0;
    for (int trial = 0; trial < 30; ++trial) {
      const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(xy(rng), xy(rng), 1.2),
                                                   2 * kPi * unit(rng), 0.6 * (unit(rng) - 0.5));
      const cv::Rect rect(static_cast<int>(unit(rng) * 600), static_cast<int>(unit(rng) * 440),
                          8 + static_cast<int>(unit(rng) * 64),
                          8 + static_cast<int>(unit(rng) * 64));
      for (const Frustum& f :
           {Frustum::ForView(camera, pose, 0.5, 200.0),
            Frustum::ForWindow(camera, pose, rect, 0.2 + unit(rng), 5 + 100 * unit(rng))}) {
        const std::vector<int> slow = BruteForceFrustumQuery(points, f);
        const int n = static_cast<int>(slow.size());
        for (int limit : {0, 1, 5, 256, 1 << 30}) {
          ASSERT_EQ(index.CountInside(f, limit), std::min(n, std::max(limit, 1)))
              << "bucket " << bucket << " trial " << trial << " limit " << limit;
        }
        std::vector<std::pair<int, int>> runs;
        index.InsideRuns(f, &runs);
        std::vector<int> fast;
        for (const auto& [begin, end] : runs) {
          ASSERT_LT(begin, end);
          for (int i = begin; i < end; ++i) fast.push_back(index.sorted_indices()[i]);
        }
        std::sort(fast.begin(), fast.end());
        ASSERT_EQ(fast, slow) << "bucket " << bucket << " trial " << trial;
        nonzero += n > 0;
        limited += n > 256;
      }
    }
    EXPECT_GT(nonzero, 20);
    EXPECT_GT(limited, 10);
  }
  const BucketIndex empty(std::vector<Eigen::Vector3d>{}, 2.0);
  std::vector<std::pair<int, int>> runs = {{0, 1}};
  empty.InsideRuns(Frustum::ForView(camera, Rigid3d(), 0.5, 10), &runs);
  EXPECT_TRUE(runs.empty());
  EXPECT_EQ(empty.CountInside(Frustum::ForView(camera, Rigid3d(), 0.5, 10), 1), 0);
}

}  // namespace
}  // namespace viewseq::synthesis_detail
