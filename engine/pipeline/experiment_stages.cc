#include "engine/pipeline/experiment_stages.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/recognition/training_set.h"
#include "engine/world/condition.h"

namespace viewseq {

Rigid3d OffsetPose(const Location& location, double camera_height_m, double along_m,
                   double lateral_m, double heading_offset_rad) {
  const Eigen::Vector2d forward(std::cos(location.heading_rad), std::sin(location.heading_rad));
  const Eigen::Vector2d right(forward.y(), -forward.x());
  const Eigen::Vector2d p = location.position + along_m * forward + lateral_m * right;
  return WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), camera_height_m),
                                 location.heading_rad + heading_offset_rad);
}

namespace {

bool InsideBox(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
               double margin) {
  return p.x() > lo.x() - margin && p.x() < hi.x() + margin && p.y() > lo.y() - margin &&
         p.y() < hi.y() + margin;
}

}  // namespace

bool CampusPoseIsFree(const Scene& scene, const Eigen::Vector2d& p,
                      const std::vector<std::vector<Eigen::Vector2d>>& routes, double clearance_m) {
  for (const auto& route : routes) {
    if (DistanceToPolyline(p, route) < clearance_m) return false;
  }
  for (const SceneBuilding& b : scene.buildings) {
    if (InsideBox(p, b.min_xy, b.max_xy, 1.0)) return false;
  }
  for (const SceneTree& t : scene.trees) {
    if ((p - t.trunk_xy).norm() < std::max(t.crown_radii.x(), t.crown_radii.y()) + 0.5) {
      return false;
    }
  }
  for (const SceneProp& prop : scene.props) {
    if (prop.kind != PropKind::kPole && InsideBox(p, prop.min_xy, prop.max_xy, 0.5)) return false;
  }
  return true;
}

bool ViewpointIsClear(const Scene& scene, const Eigen::Vector2d& p) {
  for (const SceneBuilding& b : scene.buildings) {
    if (InsideBox(p, b.min_xy, b.max_xy, 0.5)) return false;
  }
  for (const SceneTree& t : scene.trees) {
    if ((p - t.trunk_xy).norm() < t.trunk_radius_m + 0.5) return false;
  }
  for (const SceneProp& prop : scene.props) {
    if (InsideBox(p, prop.min_xy, prop.max_xy, 0.3)) return false;
  }
  return true;
}

void RenderTestTraversal(const Renderer& renderer, const std::vector<Location>& locations,
                         double camera_height_m, const ExperimentOptions& options,
                         std::uint64_t stream, ExperimentData& data) {
  const Condition condition = ConditionPreset(options.test_condition);
  Rng rng = MakeRng(options.seed, 0x7e57 + stream);
  std::uniform_real_distribution<double> jitter(-options.test_heading_jitter_deg,
                                                options.test_heading_jitter_deg);
  std::vector<Rigid3d> poses;
  data.test_true_location.clear();
  for (std::size_t l = 0; l < locations.size(); ++l) {
    for (int k = 0; k < options.inputs_per_location; ++k) {
      const double along = (k - 0.5 * (options.inputs_per_location - 1)) * options.input_spacing_m;
      poses.push_back(OffsetPose(locations[l], camera_height_m, along,
                                 options.test_lateral_offset_m, DegToRad(jitter(rng))));
      data.test_true_location.push_back(static_cast<int>(l));
    }
  }
  data.test_inputs.assign(poses.size(), cv::Mat());
  data.test_labels.assign(poses.size(), cv::Mat());
  ParallelFor(poses.size(), [&](std::size_t i) {
    RenderOptions r;
    r.threads = 1;
    r.noise_seed = HashMix(options.seed + 1 + stream * 7919, i);
    RenderResult rr = renderer.Render(data.camera, poses[i], condition, r);
    data.test_inputs[i] = rr.color;
    data.test_labels[i] = rr.labels;
  });
}

void RenderRecognizerImages(const Renderer& renderer,
                            const std::vector<VehiclePose>& acquisition_truth,
                            const std::vector<std::vector<Eigen::Vector2d>>& keep_away,
                            double camera_height_m, const ExperimentOptions& options,
                            ExperimentData& data) {
  const Scene& scene = renderer.scene();
  auto render_set = [&](const std::string& condition_name, std::uint64_t stream, int count,
                        int group, std::vector<LabelledImage>& out) {
    const Condition condition = ConditionPreset(condition_name);
    Rng pick = MakeRng(options.seed, stream);
    std::uniform_int_distribution<std::size_t> frame(0, acquisition_truth.size() - 1);
    std::uniform_real_distribution<double> turn(-kPi, kPi);
    std::uniform_real_distribution<double> across_x(scene.min_xy.x(), scene.max_xy.x());
    std::uniform_real_distribution<double> across_y(scene.min_xy.y(), scene.max_xy.y());
    std::vector<Rigid3d> poses;
    for (int i = 0; i < count; ++i) {
      Eigen::Vector2d p;
      double heading = turn(pick);
      if (options.recognizer_poses == "acquisition") {
        const VehiclePose& v = acquisition_truth[frame(pick)];
        p = v.position;
        heading += v.heading_rad;
      } else {
        for (int attempt = 0;; ++attempt) {
          p = {across_x(pick), across_y(pick)};
          if (CampusPoseIsFree(scene, p, keep_away, options.recognizer_route_clearance_m)) break;
          if (attempt > 10000) throw ComputationError("no free place for a recogniser image");
        }
      }
      poses.push_back(
          WorldFromCamFromHeading(Eigen::Vector3d(p.x(), p.y(), camera_height_m), heading));
    }
    const std::size_t first = out.size();
    out.resize(first + poses.size());
    ParallelFor(poses.size(), [&](std::size_t i) {
      RenderOptions r;
      r.threads = 1;
      r.noise_seed = HashMix(stream, i);
      RenderResult rr = renderer.Render(data.camera, poses[i], condition, r);
      out[first + i] = {rr.color, rr.labels, group};
    });
  };
  for (std::size_t c = 0; c < options.recognizer_conditions.size(); ++c) {
    render_set(options.recognizer_conditions[c], 100 + c, options.recognizer_images_per_condition,
               static_cast<int>(c), data.recognizer_train);
  }
  render_set(options.recognizer_test_condition, 999, options.recognizer_images_per_condition, 0,
             data.recognizer_test);
}

nlohmann::json DiagnoseGeneratedViews(const std::vector<std::pair<int, int>>& jobs,
                                      const std::vector<std::vector<WindowRecord>>& records,
                                      const ExperimentData& data, int generated,
                                      const Camera& camera, const std::vector<Location>& locations,
                                      int window_px) {
  const WindowGrid grid(camera.width(), camera.height(), window_px);
  const double horizon_row = camera.height() / 2.0;
  struct Tally {
    int windows = 0, labelled = 0, agree = 0;
    std::array<int, kObjectClassCount + 1> truth{};  // actual classes, by ObjectClass id
    // confusion[actual][generated] by ObjectClass id (0 = no 60 % majority)
    std::array<std::array<int, kObjectClassCount + 1>, kObjectClassCount + 1> confusion{};
    void Add(ObjectClass actual, ObjectClass made) {
      ++windows;
      ++truth[static_cast<int>(actual)];
      ++confusion[static_cast<int>(actual)][static_cast<int>(made)];
      if (actual == ObjectClass::kVoid) return;
      ++labelled;
      agree += actual == made;
    }
    nlohmann::json ToJson() const {
      nlohmann::json classes = nlohmann::json::object();
      for (int c = 1; c <= kObjectClassCount; ++c) {
        classes[std::string(ObjectClassName(static_cast<ObjectClass>(c)))] = truth[c];
      }
      return {{"windows", windows},
              {"label_agreement", labelled > 0 ? static_cast<double>(agree) / labelled : 0.0},
              {"actual_classes", classes},
              {"confusion_actual_by_generated_void_sky_tree_building_uniform_other", confusion}};
    }
  };
  // Index 0: homography above the horizon, 1: homography below, 2: no points above, 3: below.
  const char* kNames[4] = {"points_above_horizon", "points_below_horizon", "empty_above_horizon",
                           "empty_below_horizon"};
  std::array<Tally, 4> all;
  std::vector<std::array<Tally, 4>> per_location(locations.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const auto [l, v] = jobs[j];
    const cv::Mat& actual_labels = data.views[0][l][v].labels;
    const cv::Mat& generated_labels = data.views[generated][l][v].labels;
    if (actual_labels.empty() || generated_labels.empty()) continue;
    const auto a = MajorityWindowLabels(actual_labels, grid);
    const auto g = MajorityWindowLabels(generated_labels, grid);
    for (std::size_t w = 0; w < records[j].size() && w < a.size(); ++w) {
      const WindowRecord& r = records[j][w];
      const bool below = r.rect.y + 0.5 * r.rect.height > horizon_row;
      const bool empty = r.point_count == 0;
      const int k = (empty ? 2 : 0) + (below ? 1 : 0);
      all[k].Add(a[w], g[w]);
      per_location[l][k].Add(a[w], g[w]);
    }
  }
  nlohmann::json out = nlohmann::json::object();
  for (int k = 0; k < 4; ++k) out[kNames[k]] = all[k].ToJson();
  nlohmann::json per = nlohmann::json::array();
  for (std::size_t l = 0; l < per_location.size(); ++l) {
    nlohmann::json lj = {{"id", locations[l].id}};
    for (int k = 0; k < 4; ++k) lj[kNames[k]] = per_location[l][k].ToJson();
    per.push_back(lj);
  }
  out["per_location"] = per;
  return out;
}

}  // namespace viewseq

namespace viewseq {

SynthesisOptions ExperimentSynthesisOptions(const ExperimentOptions& options,
                                            const Camera& camera) {
  SynthesisOptions synthesis = options.synthesis;
  if (options.synthesis_method == SynthesisMethod::kPaper) {
    ApplySynthesisMethod(SynthesisMethod::kPaper, &synthesis);
  }
  synthesis.camera = camera;
  synthesis.window_px = options.window_px;
  return synthesis;
}

ScalingOptions ExperimentScalingOptions(const ExperimentOptions& options, const Camera& camera) {
  ScalingOptions scaling = options.scaling;
  scaling.camera = camera;
  scaling.window_px = options.window_px;
  return scaling;
}

}  // namespace viewseq
