#include "engine/world/simulator.h"

#include <algorithm>
#include <future>
#include <utility>

#include "engine/core/options.h"
#include "engine/core/rng.h"
#include "engine/io/dataset_io.h"

namespace viewseq {

void SimulationOptions::Check() const {
  CheckOption(camera.width() > 0 && camera.height() > 0, "camera", "must have a positive size");
  CheckRenderSize(camera);
  drive.Check();
  odometry.Check();
  render.Check();
  CheckOption(max_frames >= 0, "max_frames", "must be >= 0 (0 = whole route)");
}

SimulationResult SimulateAcquisition(const Scene& scene, const std::vector<Eigen::Vector2d>& route,
                                     const Condition& condition, const SimulationOptions& options,
                                     const std::filesystem::path& out_dir,
                                     const Progress& progress) {
  options.Check();
  condition.Check();
  SimulationResult result;
  result.truth = DriveRoute(route, options.drive);
  if (options.max_frames > 0 && static_cast<int>(result.truth.size()) > options.max_frames) {
    result.truth.resize(static_cast<std::size_t>(options.max_frames));
  }
  result.odometry = SimulateOdometry(result.truth, options.odometry);
  result.frame_count = static_cast<int>(result.truth.size());
  result.length_m = result.truth.back().distance_m;

  nlohmann::json provenance;
  provenance["generator"] = "viewseq world simulator";
  provenance["world"] = options.world_name;
  provenance["scene_seed"] = scene.seed;
  provenance["seed"] = options.seed;
  nlohmann::json route_json = nlohmann::json::array();
  for (const auto& p : route) route_json.push_back({p.x(), p.y()});
  provenance["route"] = route_json;
  provenance["condition"] = ConditionToJson(condition);
  provenance["drive"] = {{"spacing_m", options.drive.spacing_m},
                         {"camera_height_m", options.drive.camera_height_m},
                         {"turn_radius_m", options.drive.turn_radius_m},
                         {"speed_mps", options.drive.speed_mps}};
  provenance["odometry_noise"] = {
      {"distance_scale_error", options.odometry.distance_scale_error},
      {"distance_sigma_per_sqrt_m", options.odometry.distance_sigma_per_sqrt_m},
      {"yaw_sigma_rad_per_sqrt_m", options.odometry.yaw_sigma_rad_per_sqrt_m},
      {"yaw_bias_rad_per_m", options.odometry.yaw_bias_rad_per_m},
      {"seed", options.odometry.seed},
      {"start_at_true_pose", options.odometry.start_at_true_pose}};
  provenance["render"] = {{"shadows", options.render.shadows},
                          {"supersample", options.render.supersample},
                          {"sensor_noise", options.render.sensor_noise}};

  DatasetWriterOptions writer_options;
  writer_options.name = options.dataset_name;
  writer_options.camera = options.camera;
  writer_options.synthetic = true;
  writer_options.world = options.world_name;
  writer_options.condition = condition.name;
  writer_options.provenance_json = provenance.dump();

  progress.Update(0.0, "preparing the scene");
  const Renderer renderer(scene);
  DatasetWriter writer(out_dir, writer_options);
  // Frame i is written (PNG encoding costs about as much as the rendering) on a second thread
  // while frame i + 1 is rendered: one frame in flight, frames added in order, one at a time.
  // Declared after the writer, so that a cancelled or failed run waits for the frame in
  // flight before the writer removes its staging folder.
  std::future<void> writing;
  for (int i = 0; i < result.frame_count; ++i) {
    progress.Update(static_cast<double>(i) / result.frame_count, "rendering frames");
    const VehiclePose& pose = result.truth[static_cast<std::size_t>(i)];
    RenderOptions render = options.render;
    render.noise_seed = HashMix(options.seed, static_cast<std::uint64_t>(i));
    const RenderResult image =
        renderer.Render(options.camera, pose.world_from_cam, condition, render);
    DatasetWriterFrame frame;
    frame.timestamp = pose.timestamp;
    frame.image = image.color;
    frame.world_from_cam_truth = pose.world_from_cam;
    frame.odometry = result.odometry[static_cast<std::size_t>(i)];
    if (options.write_labels) frame.labels = image.labels;
    if (options.write_depth) frame.depth = image.depth;
    if (writing.valid()) writing.get();  // rethrows the previous frame's error
    writing = std::async(std::launch::async,
                         [&writer, frame = std::move(frame)] { writer.AddFrame(frame); });
  }
  if (writing.valid()) writing.get();
  progress.Update(1.0, "writing the dataset");
  writer.Finish();
  return result;
}

}  // namespace viewseq
