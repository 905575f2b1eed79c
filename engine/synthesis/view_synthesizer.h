#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset.h"
#include "engine/mapping/map.h"
#include "engine/synthesis/bucket_index.h"
#include "engine/synthesis/keyframe_images.h"
#include "engine/synthesis/synthesis_options.h"

namespace viewseq {

namespace synthesis_detail {
struct KeyframeLayout;
}  // namespace synthesis_detail

// Which rule filled a window of a generated view.
enum class FillRule {
  kHomography,             // points in the window: plane at their mean depth, homography
  kSkyRotation,            // no points: rotation-only mapping, keyframe within the angle limit
  kSkyRotationBeyond5Deg,  // no points and no keyframe within the limit: the closest one
  kUnfilled,               // nothing to fill it from (no keyframes)
  kScaling,                // the scaling baseline's single mapping (ScalingSynthesizer)
  kNeighbourDepth,         // no points: the plane depth its neighbouring windows agree on
  kPlaneOnGround,          // a plane standing on the ground: per pixel the nearer of the two
  kSkyLifted,     // no points above the horizon, no panorama sees the directions free: the nearest
                  // panorama's sky above them (SynthesisOptions::sky_lift_max_deg)
  kGroundNearby,  // a ground patch no keyframe sees clear: rotation only, as empty windows
                  // below the horizon (SynthesisOptions::occluded_ground_nearby)
  kSweptPlane,    // no points above the horizon: the plane at the depth where three nearby
                  // keyframes agree (SynthesisOptions::sweep_empty_windows)
};
// Every rule, in the order of the enum (legends, name lookup).
constexpr std::array<FillRule, 10> kAllFillRules = {
    FillRule::kHomography,    FillRule::kSkyRotation, FillRule::kSkyRotationBeyond5Deg,
    FillRule::kUnfilled,      FillRule::kScaling,     FillRule::kNeighbourDepth,
    FillRule::kPlaneOnGround, FillRule::kSkyLifted,   FillRule::kGroundNearby,
    FillRule::kSweptPlane};
const char* FillRuleName(FillRule rule);
// Inverse of FillRuleName; throws InputError for an unknown name.
FillRule FillRuleFromName(const std::string& name);

// How one window of a generated view was made; open to inspection (homography inspector,
// records.json).
//
// The mapping goes through a virtual pinhole view of the source keyframe: a camera at the
// keyframe's centre, rotated by `source_from_virtual` relative to the keyframe's camera frame,
// with intrinsics `virtual_K`. `homography` maps a window pixel (x, y, 1) of the new view
// (full-image pixel coordinates) to a pixel of that virtual view exactly; the image is
// sampled at keyframe.camera.Project(source_from_virtual * virtual_K^-1 * H * x). For a
// pinhole keyframe without distortion the virtual view is the keyframe itself
// (source_from_virtual = I, virtual_K = K); for an equirectangular keyframe it is centred on
// the plane patch.
struct WindowRecord {
  cv::Rect rect;             // window in the new view, pixels
  int point_count = 0;       // map points inside the window's frustum
  double plane_depth_m = 0;  // depth of the virtual plane (mean point depth); 0 without points
  int source_keyframe = -1;  // index into Map::keyframes; -1 when unfilled
  // Distance from the source keyframe's centre to the plane patch centre (homography) or
  // angle between viewing directions in degrees (sky rules).
  double source_distance_m = 0;
  double direction_angle_deg = 0;
  // Rule kSkyLifted: how far the window's directions were turned upwards, degrees.
  double sky_lift_deg = 0;
  bool patch_fully_visible = true;  // every patch corner projects into the source image
  // Map points in the line of sight from the source to the patch: 0 clear; with
  // line_of_sight_fewest counted up to 64, else 1 for some; -1 not checked (no plane, or
  // the check off).
  int line_of_sight_points = -1;
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d source_from_virtual = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d virtual_K = Eigen::Matrix3d::Identity();
  FillRule rule = FillRule::kUnfilled;
  int unfilled_pixels = 0;  // pixels of this window no source sees
  // Pixels the source does not see, filled from other keyframes (second_source_candidates).
  int second_source_pixels = 0;
  // A window without points whose corner rays all meet the map's ground plane: filled by the
  // homography through that plane (rule kHomography, point_count 0, plane_depth_m 0). The
  // plane is n . X = d in the new camera's frame (X in metres).
  bool ground_plane = false;
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();
  double plane_distance_m = 0;
  // Rule kPlaneOnGround: the window's plane stands on the ground plane. A pixel x (homogeneous,
  // full-image coordinates) is mapped by `ground_homography` when the ground is nearer along its
  // ray, i.e. when ground_inverse_depth . x > plane_inverse_depth . x (inverse depth of each
  // plane at x, K^-T n / d), else by `homography`; both lead to the same virtual view.
  Eigen::Matrix3d ground_homography = Eigen::Matrix3d::Identity();
  Eigen::Vector3d plane_inverse_depth = Eigen::Vector3d::Zero();
  Eigen::Vector3d ground_inverse_depth = Eigen::Vector3d::Zero();
};

// The homography of `record` at the window pixel (x, y): ground_homography where a
// kPlaneOnGround record's ground is nearer, homography everywhere else.
const Eigen::Matrix3d& HomographyAt(const WindowRecord& record, double x, double y);

// Wall-clock milliseconds of one Generate call by stage.
struct SynthesisTimings {
  double lookup_ms = 0;  // bucket query, point projection, per-window planes, source choice
  double warp_ms = 0;    // sampling the source images
  double total_ms = 0;
};

// A generated pinhole view with its per-window records.
struct GeneratedView {
  Camera camera;
  Rigid3d world_from_cam;
  cv::Mat image;   // CV_8UC3 BGR
  cv::Mat labels;  // CV_8UC1 ObjectClass ids, warped from keyframe labels; empty without them
  std::vector<WindowRecord> windows;  // row-major over the window grid
  int unfilled_pixels = 0;
  int points_in_view = 0;           // map points inside the view frustum
  int empty_windows = 0;            // windows filled by a sky rule
  int ground_windows = 0;           // windows without points filled through the ground plane
  int plane_on_ground_windows = 0;  // windows with a plane standing on the ground
  int sky_lifted_windows = 0;       // windows of the rule kSkyLifted
  int swept_plane_windows = 0;      // windows of the rule kSweptPlane
  int ground_nearby_windows = 0;    // windows of the rule kGroundNearby
  SynthesisTimings timings;
  std::vector<std::string> warnings;  // e.g. "no map point visible"
};

// World z of the ground plane of a metric visual-odometry map: the median keyframe height
// minus the camera height the mapping assumed (map provenance). NaN for maps without one.
double GroundHeightOfMap(const Map& map);

// The paper's window-wise homography view generation. Construction indexes the map points;
// afterwards Generate is const and safe to call from many threads at once.
class ViewSynthesizer {
 public:
  // Copies what it needs from `map` (points, keyframe poses and cameras). Images are read from
  // the keyframes' image paths on first use. Throws OptionsError for bad options, InputError
  // when the map has no keyframes.
  ViewSynthesizer(const Map& map, const SynthesisOptions& options = {});
  // The same with the source images supplied (one per keyframe, labels optional).
  ViewSynthesizer(const Map& map, std::shared_ptr<const KeyframeImages> images,
                  const SynthesisOptions& options = {});

  // Generates the view of `options.camera` at `world_from_cam` (TUM-ordered pose, camera z
  // forward). Never throws for a pose without visible points: every window is then filled by
  // the sky rule and a warning is added. Throws InputError for a non-finite pose, IoError when
  // a source image cannot be read.
  GeneratedView Generate(const Rigid3d& world_from_cam) const;
  // The same with another pinhole camera (e.g. a held-out photograph's intrinsics).
  GeneratedView Generate(const Rigid3d& world_from_cam, const Camera& camera) const;

  const SynthesisOptions& options() const { return options_; }
  const BucketIndex& index() const { return index_; }

  // World z of the ground plane used for windows without points (NaN: none).
  double ground_z() const { return ground_z_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  const KeyframeImages& images() const { return *images_; }
  std::shared_ptr<const KeyframeImages> shared_images() const { return images_; }

 private:
  SynthesisOptions options_;
  // Height (world z) of the ground plane used for empty windows; NaN when unknown or off.
  double ground_z_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Keyframe> keyframes_;
  // The keyframes' geometry and the grid of their centres (window_sources.h), built once.
  std::shared_ptr<const synthesis_detail::KeyframeLayout> keyframe_layout_;
  std::shared_ptr<const KeyframeImages> images_;
  BucketIndex index_;
  Eigen::Vector3d points_min_ = Eigen::Vector3d::Zero(), points_max_ = Eigen::Vector3d::Zero();
};

// The position in the source keyframe image (pixels) at which the window pixel `pixel` of a
// record is sampled, computed exactly through the record's homography and virtual view.
// Returns nullopt when the point falls behind the source camera.
std::optional<Eigen::Vector2d> SourcePixelOf(const WindowRecord& record,
                                             const Camera& source_camera,
                                             const Eigen::Vector2d& pixel);

// The positions at which the engine actually sampled the source for the window pixels of
// `record` (row-major over record.rect; NaN where nothing was sampled). Used by the record
// test and the homography inspector; reproduces the warp's interpolation exactly.
std::vector<Eigen::Vector2d> EngineSamplePositions(const WindowRecord& record,
                                                   const Camera& source_camera,
                                                   int mapping_grid_px);

// records.json (docs/formats.md, "Window records JSON").
nlohmann::json GeneratedViewRecordsToJson(const GeneratedView& view);

}  // namespace viewseq
