#include <cmath>

#include <gtest/gtest.h>

#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_quality.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq {
namespace {

// A small campus map made in the test: equirectangular keyframes rendered every 4 m along
// the acquisition route, and map points from their depth images on a sparse pixel grid (a
// stand-in for triangulated features: positions only, as the synthesis uses them).
struct CampusMap {
  Map map;
  std::shared_ptr<KeyframeImages> images;
};

CampusMap BuildCampusMap(const Renderer& renderer, const Scene& scene, const Condition& condition) {
  CampusMap result;
  const Camera camera = Camera::Equirectangular(512, 256);
  RenderOptions options;
  options.sensor_noise = false;
  std::vector<cv::Mat> images, labels;
  const std::vector<Eigen::Vector2d> route = SceneRoute(scene, "acquisition");
  for (std::size_t s = 0; s + 1 < route.size(); ++s) {
    const Eigen::Vector2d d = route[s + 1] - route[s];
    const double heading = std::atan2(d.y(), d.x());
    for (double along = 0; along < d.norm(); along += 4.0) {
      const Eigen::Vector2d p = route[s] + along * d.normalized();
      Keyframe keyframe;
      keyframe.id = static_cast<int>(result.map.keyframes.size());
      keyframe.camera = camera;
      keyframe.world_from_cam =
          WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), 1.2), heading);
      const RenderResult r = renderer.Render(camera, keyframe.world_from_cam, condition, options);
      for (int v = 4; v < camera.height(); v += 8) {
        for (int u = 4; u < camera.width(); u += 8) {
          const float depth = r.depth.at<float>(v, u);
          if (!std::isfinite(depth) || depth > 80) continue;
          MapPoint point;
          point.point_in_world =
              keyframe.world_from_cam * (depth * camera.Unproject(Eigen::Vector2d(u, v)));
          result.map.points.push_back(point);
        }
      }
      images.push_back(r.color);
      labels.push_back(r.labels);
      result.map.keyframes.push_back(keyframe);
    }
  }
  result.images = std::make_shared<KeyframeImages>(images, labels);
  return result;
}

TEST(CampusRun, ProposedBeatsScalingFarFromTheAcquisitionRoute) {
  const Scene scene = BuildCampusScene(1);
  const Renderer renderer(scene);
  const Condition condition = ConditionPreset("acquisition");
  const CampusMap campus = BuildCampusMap(renderer, scene, condition);
  ASSERT_GT(campus.map.points.size(), 10000u);
  SynthesisOptions options;
  options.camera = Camera::PinholeFromHfov(160, 120, 70);
  options.window_px = 8;
  const ViewSynthesizer proposed(campus.map, campus.images, options);
  ScalingOptions scaling_options;
  scaling_options.camera = options.camera;
  scaling_options.window_px = options.window_px;
  const ScalingSynthesizer scaling(campus.map, campus.images, scaling_options);
  RenderOptions render;
  render.sensor_noise = false;
  // Viewpoints on the test route 15 m and more from the acquisition route.
  const std::vector<std::pair<Eigen::Vector2d, double>> viewpoints = {
      {{-10, 10}, -kPi / 2}, {{5, -5}, 0.0}, {{-25, 25}, 0.0}};
  for (const auto& [xy, heading] : viewpoints) {
    const Rigid3d pose = WorldFromCamFromHeading(Eigen::Vector3d(xy.x(), xy.y(), 1.2), heading);
    const RenderResult actual = renderer.Render(options.camera, pose, condition, render);
    const GeneratedView p = proposed.Generate(pose);
    const GeneratedView s = scaling.Generate(pose);
    const ViewQuality qp =
        CompareViews(p.image, actual.color, p.labels, actual.labels, 8, p.unfilled_pixels);
    const ViewQuality qs =
        CompareViews(s.image, actual.color, s.labels, actual.labels, 8, s.unfilled_pixels);
    std::printf(
        "campus (%.0f, %.0f): proposed SSIM %.3f labels %.3f | scaling SSIM %.3f labels "
        "%.3f\n",
        xy.x(), xy.y(), qp.ssim, qp.label_agreement, qs.ssim, qs.label_agreement);
    // The paper's criterion is the similarity of the recognition results (window labels).
    // Grey-level SSIM is printed but not asserted: at these small sizes the window seams of
    // the proposed view cost it as much as the wrong geometry costs the scaled view (see
    // docs/modules/synthesis.md, Figures).
    EXPECT_GT(qp.label_agreement, qs.label_agreement) << xy.transpose();
    EXPECT_GT(qp.label_agreement, 0.6) << xy.transpose();
  }
}

}  // namespace
}  // namespace viewseq
