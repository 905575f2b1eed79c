// Issue 20's scale target: a synthetic map of 5M points and 20 000 keyframes is saved as a
// map folder, loaded, indexed and asked for views, and the per-view time is compared, in the
// same run and at the same viewpoints, with maps of the same layout at 10k points (with the
// 40 keyframes nearest to the viewpoints, as synthesis_bench, and with all 20 000).
//
//   VIEWSEQ_THREADS=1 scale_bench [--points N] [--keyframes K] [--views V] [--dir DIR]
//
// (VIEWSEQ_THREADS=1: a view on one thread, whose CPU time is what is timed.)
//
// The layout: parallel roads 40 m apart, keyframes (equirectangular 1024x512) every metre
// along them, box buildings between the roads with the points on their walls. Keyframe
// images are 16 noise images shared by path (their content does not matter for the cost).
// Prints wall and CPU seconds of each stage, the resident memory after each and its peak.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/resource.h>

#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/mapping/map_io.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {
namespace {

constexpr double kRoadSpacingM = 40.0;
constexpr double kKeyframeSpacingM = 1.0;
constexpr int kSharedImages = 16;

struct Settings {
  long points = 5000000;
  int keyframes = 20000;
  int views = 32;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "viewseq_scale_bench";
};

double ProcessCpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// Resident memory now and at its peak (MB), from /proc/self/status.
double StatusMb(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while (std::getline(status, line)) {
    if (line.compare(0, n, field) == 0) return std::atof(line.c_str() + n + 1) / 1024.0;
  }
  return 0;
}

// Times one stage: wall and process CPU seconds, and memory afterwards.
template <typename F>
void Stage(const char* name, F&& work) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = ProcessCpuSeconds();
  work();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-34s %9.2f s wall %9.2f s CPU   rss %7.0f MB  peak %7.0f MB\n", name, wall,
              ProcessCpuSeconds() - c0, StatusMb("VmRSS:"), StatusMb("VmHWM:"));
  std::fflush(stdout);
}

int RoadCount(const Settings& s, double road_length_m) {
  return std::max(1, static_cast<int>(std::ceil(s.keyframes * kKeyframeSpacingM / road_length_m)));
}

// Keyframes along the roads y = r * kRoadSpacingM, x in [0, road_length_m), heading +x.
std::vector<Keyframe> RoadKeyframes(const Settings& s, double road_length_m,
                                    const std::vector<std::filesystem::path>& images) {
  std::vector<Keyframe> keyframes;
  const int per_road = static_cast<int>(road_length_m / kKeyframeSpacingM);
  for (int k = 0; k < s.keyframes; ++k) {
    Keyframe keyframe;
    keyframe.id = k;
    keyframe.timestamp = k;
    keyframe.camera = Camera::Equirectangular(1024, 512);
    const double x = (k % per_road) * kKeyframeSpacingM;
    const double y = (k / per_road) * kRoadSpacingM;
    keyframe.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(x, y, 1.2), 0.0);
    keyframe.image_path = images[static_cast<std::size_t>(k % kSharedImages)];
    keyframes.push_back(keyframe);
  }
  return keyframes;
}

// `count` points on the walls of box buildings between the roads: blocks 20-40 m long with
// 8 m gaps, set 6 m back from both roads, 4-18 m high. Every map of the run draws from the
// same boxes, so a smaller map is a thinner sample of the same walls.
std::vector<MapPoint> WallPoints(long count, int roads, double road_length_m) {
  struct Box {
    double x0, x1, y0, y1, height;
  };
  std::vector<Box> boxes;
  Rng layout = MakeRng(20, 0);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int r = 0; r + 1 < roads || (roads == 1 && r == 0); ++r) {
    for (double x = 4; x < road_length_m - 20;) {
      const double length = 20 + 20 * unit(layout);
      boxes.push_back({x, std::min(x + length, road_length_m), r * kRoadSpacingM + 6,
                       (r + 1) * kRoadSpacingM - 6, 4 + 14 * unit(layout)});
      x += length + 8;
    }
  }
  std::vector<double> area(boxes.size());
  double total = 0;
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const Box& box = boxes[b];
    total += 2 * ((box.x1 - box.x0) + (box.y1 - box.y0)) * box.height;
    area[b] = total;
  }
  std::vector<MapPoint> points(static_cast<std::size_t>(count));
  Rng rng = MakeRng(21, static_cast<std::uint64_t>(count));
  for (MapPoint& point : points) {
    const double pick = unit(rng) * total;
    const Box& b = boxes[static_cast<std::size_t>(std::lower_bound(area.begin(), area.end(), pick) -
                                                  area.begin())];
    const double t = unit(rng), z = unit(rng) * b.height;
    const double along = t * 2 * ((b.x1 - b.x0) + (b.y1 - b.y0));
    const double w = b.x1 - b.x0, d = b.y1 - b.y0;
    Eigen::Vector2d p;
    if (along < w) {
      p = {b.x0 + along, b.y0};
    } else if (along < w + d) {
      p = {b.x1, b.y0 + (along - w)};
    } else if (along < 2 * w + d) {
      p = {b.x1 - (along - w - d), b.y1};
    } else {
      p = {b.x0, b.y1 - (along - 2 * w - d)};
    }
    point.point_in_world = Eigen::Vector3d(p.x(), p.y(), z);
  }
  return points;
}

// Viewpoints 2 m beside the middle road's middle stretch, looking in various directions.
std::vector<Rigid3d> ViewPoses(int views, int roads, double road_length_m) {
  std::vector<Rigid3d> poses;
  const double y = (roads / 2) * kRoadSpacingM + 2;
  for (int i = 0; i < views; ++i) {
    const double x = 0.5 * road_length_m - 16 + i;
    poses.push_back(WorldFromCamFromHeading(Eigen::Vector3d(x, y, 1.2), 0.7 * i));
  }
  return poses;
}

// Mean CPU ms of one view over `poses`, after one warm-up pass (source images decoded).
double MeanViewMs(const ViewSynthesizer& synthesizer, const std::vector<Rigid3d>& poses) {
  for (const Rigid3d& pose : poses) (void)synthesizer.Generate(pose);
  double total = 0;
  for (const Rigid3d& pose : poses) {
    const double t0 = ThreadCpuMs();
    const GeneratedView view = synthesizer.Generate(pose);
    total += ThreadCpuMs() - t0;
    if (view.image.empty()) std::abort();
  }
  return total / static_cast<double>(poses.size());
}

int Run(const Settings& s) {
  namespace fs = std::filesystem;
  fs::create_directories(s.dir);
  std::vector<fs::path> images;
  for (int i = 0; i < kSharedImages; ++i) {
    cv::Mat image(512, 1024, CV_8UC3);
    cv::randu(image, 0, 255);
    images.push_back(s.dir / ("keyframe_" + std::to_string(i) + ".png"));
    cv::imwrite(images.back().string(), image);
  }
  const double road_length_m = std::min(1000.0, s.keyframes * kKeyframeSpacingM);
  const int roads = RoadCount(s, road_length_m);
  std::printf("scale_bench: %ld points, %d keyframes on %d roads of %.0f m, %d views\n", s.points,
              s.keyframes, roads, road_length_m, s.views);
  const std::vector<Rigid3d> poses = ViewPoses(s.views, roads, road_length_m);
  SynthesisOptions options;
  options.ground_height_m = 0.0;

  // The large map through its folder.
  const fs::path map_dir = s.dir / "map";
  {
    Map map;
    Stage("build the map in memory", [&] {
      map.keyframes = RoadKeyframes(s, road_length_m, images);
      map.points = WallPoints(s.points, roads, road_length_m);
      map.bucket_size_m = 2.0;
      map.dataset_root = s.dir;
      map.provenance = {{"method", "scale_bench"}};
      map.id = ProvenanceId(map.provenance);
    });
    Stage("save the map folder", [&] { SaveMap(map, map_dir); });
  }
  Map large;
  Stage("load the map folder", [&] { large = LoadMap(map_dir); });
  std::shared_ptr<KeyframeImages> sources;
  Stage("source images (lazy)", [&] { sources = KeyframeImagesForMap(large, nullptr); });
  std::unique_ptr<ViewSynthesizer> at_large;
  Stage("index (ViewSynthesizer)",
        [&] { at_large = std::make_unique<ViewSynthesizer>(large, sources, options); });
  double large_ms = 0;
  Stage("views (warm-up and timed)", [&] { large_ms = MeanViewMs(*at_large, poses); });
  at_large.reset();

  // The same layout at 10k points: all keyframes, and the 40 nearest to the viewpoints.
  Map small;
  small.keyframes = std::move(large.keyframes);
  small.bucket_size_m = large.bucket_size_m;
  small.points = WallPoints(10000, roads, road_length_m);
  large = Map();
  double small_all_ms = 0, small_near_ms = 0;
  {
    const ViewSynthesizer at_small(small, sources, options);
    small_all_ms = MeanViewMs(at_small, poses);
  }
  {
    Map near = small;
    const Eigen::Vector3d middle = poses[poses.size() / 2].translation;
    std::sort(near.keyframes.begin(), near.keyframes.end(),
              [&](const Keyframe& a, const Keyframe& b) {
                return (a.world_from_cam.translation - middle).squaredNorm() <
                       (b.world_from_cam.translation - middle).squaredNorm();
              });
    near.keyframes.resize(std::min<std::size_t>(40, near.keyframes.size()));
    const ViewSynthesizer at_near(near, KeyframeImagesForMap(near, nullptr), options);
    small_near_ms = MeanViewMs(at_near, poses);
  }
  std::printf("\nCPU ms per 640x480 view (one thread), mean of %d views:\n", s.views);
  std::printf("  %ld points, %d keyframes      %8.2f\n", s.points, s.keyframes, large_ms);
  std::printf("  10000 points, %d keyframes     %8.2f\n", s.keyframes, small_all_ms);
  std::printf("  10000 points, 40 keyframes        %8.2f\n", small_near_ms);
  std::printf("ratio large / 10k with 40 keyframes: %.2f (target 1.5)\n", large_ms / small_near_ms);
  std::printf("ratio large / 10k with all keyframes: %.2f\n", large_ms / small_all_ms);
  std::printf("peak resident memory %.0f MB\n", StatusMb("VmHWM:"));
  fs::remove_all(s.dir);
  return 0;
}

}  // namespace
}  // namespace viewseq

int main(int argc, char** argv) {
  viewseq::Settings s;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--points") == 0) {
      s.points = std::atol(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--keyframes") == 0) {
      s.keyframes = std::atoi(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--views") == 0) {
      s.views = std::atoi(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--dir") == 0) {
      s.dir = argv[i + 1];
    } else {
      std::fprintf(stderr,
                   "usage: scale_bench [--points N] [--keyframes K] [--views V] [--dir DIR]\n");
      return 2;
    }
  }
  if (s.points < 1 || s.keyframes < 1 || s.views < 1) {
    std::fprintf(stderr, "scale_bench: --points, --keyframes and --views must be positive\n");
    return 2;
  }
  if (std::getenv("VIEWSEQ_THREADS")) cv::setNumThreads(viewseq::DefaultThreadCount());
  return viewseq::Run(s);
}
