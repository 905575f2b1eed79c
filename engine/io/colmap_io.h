#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"

namespace viewseq {

// A COLMAP sparse model (cameras, images, points3D) as COLMAP stores it, in either of its
// two forms: text (cameras.txt, images.txt, points3D.txt) or binary (*.bin). Values are
// COLMAP's own: pixel coordinates with the centre of the top-left pixel at (0.5, 0.5), image
// poses as cam_from_world. Conversion to this project's conventions is ColmapCameraToCamera
// and ColmapImage::world_from_cam.
struct ColmapCamera {
  std::uint32_t id = 0;
  std::string model;  // "SIMPLE_PINHOLE", "PINHOLE", "SIMPLE_RADIAL", "RADIAL", "OPENCV", ...
  int width = 0, height = 0;
  std::vector<double> params;
};

struct ColmapPoint2D {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // COLMAP pixels (top-left pixel centre 0.5)
  std::int64_t point3d_id = -1;                  // -1: not a point of the model
};

struct ColmapImage {
  std::uint32_t id = 0;
  Rigid3d cam_from_world;
  std::uint32_t camera_id = 0;
  std::string name;  // relative to the model's image folder
  std::vector<ColmapPoint2D> points2d;

  Rigid3d world_from_cam() const { return cam_from_world.Inverse(); }
};

struct ColmapTrackElement {
  std::uint32_t image_id = 0;
  std::uint32_t point2d_index = 0;
};

struct ColmapPoint3D {
  std::int64_t id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::uint8_t r = 0, g = 0, b = 0;
  double error = 0;
  std::vector<ColmapTrackElement> track;
};

struct ColmapModel {
  std::vector<ColmapCamera> cameras;
  std::vector<ColmapImage> images;
  std::vector<ColmapPoint3D> points;

  const ColmapCamera* FindCamera(std::uint32_t id) const;
  const ColmapImage* FindImage(std::uint32_t id) const;
};

// The number of parameters of a COLMAP camera model by name, or -1 for a name COLMAP does not
// know. The binary files store models by number; ColmapModelName maps it (empty: unknown).
int ColmapModelParamCount(const std::string& model);
std::string ColmapModelName(int model_id);

// True when `folder` holds cameras.txt/images.txt/points3D.txt or the three .bin files.
bool IsColmapModel(const std::filesystem::path& folder);

// Reads a model folder: the text files when cameras.txt is there, else the binary ones.
// Checks everything it reads and throws InputError naming file, line (text) and field
// (`CAMERA_ID`, `MODEL`, `PARAMS`, `QW`, `NAME`, `POINTS2D`, `TRACK`, ...): unknown models,
// a parameter count that is not the model's, non-finite numbers, a zero quaternion, an image
// whose camera is missing, a track naming a missing image or 2D point, a 2D point naming a
// missing 3D point, repeated ids; in binary files counts that the file is too short to hold
// (checked before anything is allocated for them). Throws IoError when a file cannot be read.
ColmapModel ReadColmapModel(const std::filesystem::path& folder);
ColmapModel ParseColmapText(const std::string& cameras, const std::string& images,
                            const std::string& points, const std::filesystem::path& folder);
ColmapModel ParseColmapBinary(const std::string& cameras, const std::string& images,
                              const std::string& points, const std::filesystem::path& folder);

// Writes the model as a folder of the three text (or binary) files, staged and renamed into
// place (an existing folder at `folder` is replaced whole). Throws IoError.
void WriteColmapModel(const ColmapModel& model, const std::filesystem::path& folder, bool binary);
std::string FormatColmapCamerasText(const ColmapModel& model);
std::string FormatColmapImagesText(const ColmapModel& model);
std::string FormatColmapPointsText(const ColmapModel& model);

// The camera in this project's model (pixel centres at integer coordinates, OpenCV's
// radial-tangential distortion with k3 = 0). SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL
// and OPENCV are exact; any other model throws InputError naming `file`, field `MODEL` and the
// model ("OPENCV_FISHEYE cannot be represented ...").
Camera ColmapCameraToCamera(const ColmapCamera& camera, const std::string& file);
// The inverse for a pinhole camera: PINHOLE without distortion, else OPENCV. Throws
// InputError for an equirectangular camera (COLMAP has no such model).
ColmapCamera CameraToColmapCamera(const Camera& camera, std::uint32_t id);

// Pixel conversions between this project's convention and COLMAP's (+0.5 / -0.5).
inline Eigen::Vector2d PixelToColmap(const Eigen::Vector2d& pixel) {
  return pixel + Eigen::Vector2d(0.5, 0.5);
}
inline Eigen::Vector2d PixelFromColmap(const Eigen::Vector2d& colmap) {
  return colmap - Eigen::Vector2d(0.5, 0.5);
}

}  // namespace viewseq
