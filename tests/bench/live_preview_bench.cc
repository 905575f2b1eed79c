// The live preview's rate at 640x480 on the built-in campus: proposed and scaled views are
// regenerated while a location is dragged, through the studio's PreviewWorker (one worker,
// latest-request slot). Prints the delivered preview rate and the per-view generation times.
//
// The map: equirectangular keyframes rendered along the campus acquisition route at their true
// poses, with sparse points lifted from the rendered depth at corner features of each keyframe
// (the density of a triangulated feature map, without running visual odometry here).
#include <QApplication>
#include <QElapsedTimer>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "engine/recognition/training_set.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#include "widgets/homography_inspector.h"
#include "widgets/live_preview.h"
#include "widgets/view_comparison.h"

namespace viewseq {
namespace {

struct Fixture {
  std::shared_ptr<const Renderer> renderer;
  Map map;
  std::shared_ptr<const ViewSynthesizer> proposed;
  std::shared_ptr<const ScalingSynthesizer> scaling;
  std::vector<Eigen::Vector2d> route;
};

const Fixture& GetFixture() {
  static const Fixture fixture = [] {
    Fixture f;
    const Scene scene = BuildCampusScene(1);
    f.renderer = std::make_shared<Renderer>(scene);
    const Renderer& renderer = *f.renderer;
    const Condition condition = ConditionPreset("acquisition");
    const Camera camera = Camera::Equirectangular(1024, 512);
    f.route = SceneRoute(scene, "acquisition");
    // Keyframes every 1.5 m along the first 30 m of the route.
    const Eigen::Vector2d a = f.route[0], b = f.route[1];
    const Eigen::Vector2d dir = (b - a).normalized();
    const double heading = std::atan2(dir.y(), dir.x());
    std::vector<cv::Mat> images;
    std::vector<cv::Mat> labels;
    RenderOptions render;
    render.sensor_noise = false;
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector2d p = a + (1.5 * k) * dir;
      Keyframe kf;
      kf.id = k;
      kf.camera = camera;
      kf.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2), heading);
      const RenderResult r = renderer.Render(camera, kf.world_from_cam, condition, render);
      cv::Mat grey;
      cv::cvtColor(r.color, grey, cv::COLOR_BGR2GRAY);
      std::vector<cv::Point2f> corners;
      cv::goodFeaturesToTrack(grey, corners, 600, 0.01, 8);
      for (const cv::Point2f& c : corners) {
        const float depth = r.depth.at<float>(cvRound(c.y), cvRound(c.x));
        if (!std::isfinite(depth) || depth > 80) continue;
        MapPoint point;
        point.point_in_world =
            kf.world_from_cam * (depth * camera.Unproject(Eigen::Vector2d(c.x, c.y)));
        f.map.points.push_back(point);
      }
      f.map.keyframes.push_back(kf);
      images.push_back(r.color);
      labels.push_back(r.labels);
    }
    f.map.bucket_size_m = 2.0;
    auto shared_images = std::make_shared<KeyframeImages>(std::move(images), std::move(labels));
    SynthesisOptions options;  // 640x480, 70 degrees, 32 px windows
    f.proposed = std::make_shared<ViewSynthesizer>(f.map, shared_images, options);
    f.scaling = std::make_shared<ScalingSynthesizer>(f.map, shared_images);
    std::printf("map: %zu keyframes (equirect 1024x512), %zu points\n", f.map.keyframes.size(),
                f.map.points.size());
    return f;
  }();
  return fixture;
}

// The pose of the dragged location at time t: moving along the route, 1 m to its side,
// with the heading swinging by +-10 degrees.
widgets::PreviewRequest DragRequest(const Fixture& f, double t) {
  const Eigen::Vector2d a = f.route[0], b = f.route[1];
  const Eigen::Vector2d dir = (b - a).normalized();
  const Eigen::Vector2d side(-dir.y(), dir.x());
  const Eigen::Vector2d p = a + (8.0 + 2.0 * t) * dir + 1.0 * side;
  widgets::PreviewRequest request;
  request.location_index = 0;
  request.position_in_world = Eigen::Vector3d(p.x(), p.y(), 1.2);
  request.heading_rad = std::atan2(dir.y(), dir.x()) + DegToRad(10.0) * std::sin(2.0 * t);
  return request;
}

void BM_GenerateProposed640x480(benchmark::State& state) {
  const Fixture& f = GetFixture();
  double t = 0;
  for (auto _ : state) {
    const auto request = DragRequest(f, t += 0.05);
    benchmark::DoNotOptimize(f.proposed->Generate(
        WorldFromCamFromHeading(request.position_in_world, request.heading_rad)));
  }
}
BENCHMARK(BM_GenerateProposed640x480)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_GenerateScaling640x480(benchmark::State& state) {
  const Fixture& f = GetFixture();
  double t = 0;
  for (auto _ : state) {
    const auto request = DragRequest(f, t += 0.05);
    benchmark::DoNotOptimize(f.scaling->Generate(
        WorldFromCamFromHeading(request.position_in_world, request.heading_rad)));
  }
}
BENCHMARK(BM_GenerateScaling640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A continuous drag for 6 s: a new position every 8 ms (a 125 Hz mouse), through the worker,
// both views per frame. Reports the delivered preview rate.
void BM_LivePreviewDrag640x480(benchmark::State& state) {
  const Fixture& f = GetFixture();
  for (auto _ : state) {
    widgets::PreviewWorker worker(widgets::MakeSynthesisPreviewGenerator(f.proposed, f.scaling));
    QElapsedTimer clock;
    clock.start();
    std::uint64_t last_delivered = 0;
    while (clock.elapsed() < 6000) {
      worker.Request(DragRequest(f, clock.elapsed() / 1000.0));
      QCoreApplication::processEvents(QEventLoop::AllEvents, 8);
      std::this_thread::sleep_for(std::chrono::milliseconds(8));
      last_delivered = worker.DeliveredCount();
    }
    const double seconds = clock.elapsed() / 1000.0;
    state.counters["views_per_s"] = static_cast<double>(last_delivered) / seconds;
    state.counters["rate_last_1s"] = worker.DeliveredRate();
    state.counters["generate_ms"] = 1000.0 * worker.MeanGenerateSeconds();
    state.counters["dropped"] = static_cast<double>(worker.DroppedCount());
    std::printf(
        "live preview 640x480: %.1f views/s over %.1f s (%llu frames, %llu stale "
        "positions dropped, mean generation %.1f ms for proposed + scaled)\n",
        last_delivered / seconds, seconds, static_cast<unsigned long long>(last_delivered),
        static_cast<unsigned long long>(worker.DroppedCount()),
        1000.0 * worker.MeanGenerateSeconds());
    worker.Stop();
  }
}
BENCHMARK(BM_LivePreviewDrag640x480)->Unit(benchmark::kMillisecond)->Iterations(1);

// Screenshots for the documentation: the comparison with label markers and the inspector at a
// location 2 m beside the acquisition route. Written when VIEWSEQ_SCREENSHOT_DIR is set.
void WriteScreenshots(const std::filesystem::path& dir) {
  const Fixture& f = GetFixture();
  const Eigen::Vector2d a = f.route[0], b = f.route[1];
  const Eigen::Vector2d dir2 = (b - a).normalized();
  const Eigen::Vector2d p = a + 12.0 * dir2 + 2.0 * Eigen::Vector2d(-dir2.y(), dir2.x());
  const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2),
                                               std::atan2(dir2.y(), dir2.x()) + DegToRad(8));
  const GeneratedView proposed = f.proposed->Generate(pose);
  const GeneratedView scaled = f.scaling->Generate(pose);
  const RenderResult actual =
      f.renderer->Render(f.proposed->options().camera, pose, ConditionPreset("acquisition"));
  const WindowGrid grid(640, 480, 32);
  std::vector<cv::Rect> rects;
  for (int i = 0; i < grid.count(); ++i) rects.push_back(grid.WindowRect(i));
  auto classes = [&](const cv::Mat& labels) {
    return labels.empty() ? std::vector<ObjectClass>{} : MajorityWindowLabels(labels, grid);
  };
  widgets::ComparisonLocation location;
  location.name = "12 m along the acquisition route, 2 m to its left, turned 8 deg";
  location.actual = {actual.color, rects, classes(actual.labels), {}, {}};
  location.proposed = {proposed.image, rects, classes(proposed.labels), {}, {}};
  location.scaled = {scaled.image, rects, classes(scaled.labels), {}, {}};
  widgets::ComputeComparisonFigures(&location);
  std::filesystem::create_directories(dir);
  widgets::ViewComparison comparison;
  comparison.resize(1200, 400);
  comparison.SetLocations({location});
  comparison.show();
  QApplication::processEvents();
  comparison.grab().save(QString::fromStdString((dir / "comparison_labels.png").string()));
  widgets::HomographyInspector inspector;
  inspector.resize(1200, 560);
  std::vector<Eigen::Vector3d> points;
  for (const MapPoint& m : f.map.points) points.push_back(m.point_in_world);
  inspector.SetView(widgets::MakeInspectedView(proposed, f.map.keyframes, &points),
                    [&](int k) { return f.proposed->images().Image(k); });
  inspector.SetColouring(widgets::HomographyInspector::Colouring::kByRule);
  // A window with a plane, in the middle band of the view.
  int chosen = 0;
  for (int i = 0; i < static_cast<int>(proposed.windows.size()); ++i) {
    if (proposed.windows[i].rule == FillRule::kHomography && grid.RowOf(i) >= 6) {
      chosen = i;
      break;
    }
  }
  inspector.SelectWindow(chosen);
  inspector.show();
  QApplication::processEvents();
  inspector.grab().save(QString::fromStdString((dir / "inspection_inspector.png").string()));
  std::printf(
      "screenshots written to %s (proposed SSIM %.3f, labels %.1f %%; scaling SSIM "
      "%.3f, labels %.1f %%)\n",
      dir.string().c_str(), location.proposed.ssim.value_or(-1),
      100 * location.proposed.label_agreement.value_or(-1), location.scaled.ssim.value_or(-1),
      100 * location.scaled.label_agreement.value_or(-1));
}

}  // namespace
}  // namespace viewseq

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QApplication app(argc, argv);
  if (const char* dir = std::getenv("VIEWSEQ_SCREENSHOT_DIR")) {
    viewseq::WriteScreenshots(dir);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
