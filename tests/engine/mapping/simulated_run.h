#pragma once

// Renders a short drive through the built-in campus and writes it as a dataset folder, for
// the mapping tests and the benchmark. Poses, odometry noise and depth come from the world
// module's scene and renderer; the drive itself is laid out here (a straight stretch that
// bends into a gentle curve) so the tests choose their own length and image size.

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "engine/core/rng.h"
#include "engine/io/dataset_io.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"

namespace viewseq::testing {

struct SimulatedRunOptions {
  Camera camera = Camera::Equirectangular(512, 256);
  int frames = 16;
  double spacing_m = 0.3;
  double camera_height_m = 1.2;
  // Heading change per frame after the first half of the run (a curve).
  double turn_deg_per_frame = 1.0;
  int turn_from_frame = -1;                          // -1: from the middle of the run
  Eigen::Vector2d start = Eigen::Vector2d(-45, 40);  // on the acquisition road
  double start_heading_rad = 0;
  bool odometry = true;
  double odometry_scale_error = 0.01;     // +1 % distance
  double odometry_yaw_sigma_rad = 0.002;  // per step
  bool depth = true;
  bool sensor_noise = true;
  std::uint64_t seed = 1;
};

inline Dataset WriteSimulatedRun(const std::filesystem::path& folder,
                                 const SimulatedRunOptions& options) {
  static const Scene scene = BuildCampusScene(1);
  static const Renderer renderer(scene);
  const Condition condition = ConditionPreset("acquisition");
  DatasetWriterOptions writer_options;
  writer_options.name = "mapping-test-run";
  writer_options.camera = options.camera;
  writer_options.synthetic = true;
  writer_options.world = "campus";
  writer_options.condition = condition.name;
  DatasetWriter writer(folder, writer_options);
  Rng rng = MakeRng(options.seed, 99);
  std::normal_distribution<double> yaw_noise(0.0, options.odometry_yaw_sigma_rad);
  Eigen::Vector2d position = options.start;
  double heading = options.start_heading_rad;
  OdometrySample odometry{0, position.x(), position.y(), heading};
  for (int i = 0; i < options.frames; ++i) {
    if (i > 0) {
      const int turn_from =
          options.turn_from_frame >= 0 ? options.turn_from_frame : options.frames / 2 + 1;
      const double turn = i >= turn_from ? DegToRad(options.turn_deg_per_frame) : 0.0;
      // Drive along the chord of the turn.
      const double mid = heading + 0.5 * turn;
      const Eigen::Vector2d step =
          options.spacing_m * Eigen::Vector2d(std::cos(mid), std::sin(mid));
      position += step;
      heading += turn;
      const double measured = options.spacing_m * (1.0 + options.odometry_scale_error);
      const double measured_turn = turn + yaw_noise(rng);
      const double measured_mid = odometry.yaw + 0.5 * measured_turn;
      odometry.x += measured * std::cos(measured_mid);
      odometry.y += measured * std::sin(measured_mid);
      odometry.yaw += measured_turn;
    }
    odometry.timestamp = i * options.spacing_m;
    const Rigid3d world_from_cam = WorldFromCamFromHeading(
        Eigen::Vector3d(position.x(), position.y(), options.camera_height_m), heading);
    RenderOptions render;
    render.sensor_noise = options.sensor_noise;
    render.noise_seed = HashMix(options.seed, static_cast<std::uint64_t>(i));
    const RenderResult result = renderer.Render(options.camera, world_from_cam, condition, render);
    DatasetWriterFrame frame;
    frame.timestamp = odometry.timestamp;
    frame.image = result.color;
    frame.world_from_cam_truth = world_from_cam;
    if (options.odometry) frame.odometry = odometry;
    if (options.depth) frame.depth = result.depth;
    writer.AddFrame(frame);
  }
  return writer.Finish();
}

}  // namespace viewseq::testing
