#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/pipeline/experiment.h"
#include "engine/pipeline/experiment_data.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#include "engine/world/vehicle.h"

// Stages of the campus experiment shared by RunExperiment (Table I) and RunStudy (the
// distance study). Private to the localization module.
namespace viewseq {

// A pose `along_m` ahead of and `lateral_m` to the right of a location, turned by
// `heading_offset_rad`.
Rigid3d OffsetPose(const Location& location, double camera_height_m, double along_m,
                   double lateral_m, double heading_offset_rad);

// A camera position for a recogniser image: inside the scene, outside buildings (1 m margin),
// tree crowns and box props, at least `clearance_m` from every polyline of `routes`.
bool CampusPoseIsFree(const Scene& scene, const Eigen::Vector2d& p,
                      const std::vector<std::vector<Eigen::Vector2d>>& routes, double clearance_m);

// A viewpoint a camera can stand at: outside buildings (0.5 m margin), tree trunks (0.5 m
// beyond the trunk) and box props. Crowns are above the camera and do not count.
bool ViewpointIsClear(const Scene& scene, const Eigen::Vector2d& p);

// The evaluation traversal (options.test_condition, offset sideways, heading jitter,
// options.inputs_per_location inputs around every location), rendered into
// data.test_inputs / test_labels / test_true_location. `stream` separates the random draws of
// several routes of one seed (0 for the experiment's test route).
void RenderTestTraversal(const Renderer& renderer, const std::vector<Location>& locations,
                         double camera_height_m, const ExperimentOptions& options,
                         std::uint64_t stream, ExperimentData& data);

// The recogniser's training images (options.recognizer_conditions) and held-out images
// (options.recognizer_test_condition), rendered into data.recognizer_train / recognizer_test.
// Poses: along `acquisition_truth` or anywhere on the campus away from `keep_away`
// (options.recognizer_poses).
void RenderRecognizerImages(const Renderer& renderer,
                            const std::vector<VehiclePose>& acquisition_truth,
                            const std::vector<std::vector<Eigen::Vector2d>>& keep_away,
                            double camera_height_m, const ExperimentOptions& options,
                            ExperimentData& data);

// Where generated views go wrong, per location and for all views: windows filled by the
// homography of their map points and windows without points, split at the horizon, each with
// the share of windows whose generated label (majority, 60 %) equals the actual view's.
// `generated` indexes data.views (1: proposed); `records[j]` are the window records of view
// `jobs[j]` = (location, view).
nlohmann::json DiagnoseGeneratedViews(const std::vector<std::pair<int, int>>& jobs,
                                      const std::vector<std::vector<WindowRecord>>& records,
                                      const ExperimentData& data, int generated,
                                      const Camera& camera, const std::vector<Location>& locations,
                                      int window_px);

}  // namespace viewseq

namespace viewseq {

// The synthesis and scaling settings of the experiment's proposed and scaling views (the
// view camera and window grid of `options`), shared by the experiment and the study.
SynthesisOptions ExperimentSynthesisOptions(const ExperimentOptions& options, const Camera& camera);
ScalingOptions ExperimentScalingOptions(const ExperimentOptions& options, const Camera& camera);

}  // namespace viewseq
