#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/progress.h"
#include "engine/io/colmap_io.h"
#include "engine/io/dataset.h"
#include "engine/mapping/map.h"

namespace viewseq {

// What ImportColmap did.
struct ColmapImportReport {
  int images = 0;
  int points = 0;
  std::string camera;
  std::vector<std::string> warnings;
};

// Imports a COLMAP model (text or binary, engine/io/colmap_io.h) with its images as a
// dataset folder of posed images: the images in name order (decoded and written as PNG), each
// image's pose as ground truth (groundtruth.tum, so `viewseq map --posed` and `viewseq info`
// use it), timestamps the frame indices. Every image must use cameras of one intrinsics (a
// dataset holds one camera); the camera models are those ColmapCameraToCamera represents.
// When `map_out` is not empty, also writes a map folder of the model itself there: the
// dataset's frames as keyframes at the model's poses and the model's 3D points (provenance
// method `colmap`), ready for `viewseq generate`.
// Throws InputError naming the file and field (a missing image, an image whose size is not
// its camera's, cameras of different intrinsics, an unsupported model), IoError.
ColmapImportReport ImportColmap(const std::filesystem::path& model_dir,
                                const std::filesystem::path& images_dir,
                                const std::filesystem::path& out,
                                const std::filesystem::path& map_out, const Progress& progress);

// The map of a COLMAP model whose images are the frames of `dataset` (matched by image file
// name, in the dataset's order of frames): keyframes at the model's poses, its points.
Map MapFromColmap(const ColmapModel& model, const Dataset& dataset,
                  const std::filesystem::path& model_dir);

// The map as a COLMAP model: one camera per distinct keyframe camera (PINHOLE, or OPENCV with
// distortion), one image per keyframe named by its path relative to the map's dataset root,
// one 3D point per map point. The map keeps no per-point observations, so a point's track is
// the keyframes that see it: in front of the camera and inside the image, the
// `max(2, observations)` nearest such keyframes; its 2D points are its projections there.
// Points that no keyframe sees are left out (counted in `points_without_view`). Throws
// InputError for an equirectangular map (COLMAP has no such camera).
ColmapModel ColmapFromMap(const Map& map, int* points_without_view = nullptr);

}  // namespace viewseq
