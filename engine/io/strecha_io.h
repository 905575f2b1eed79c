#pragma once

#include <filesystem>
#include <string>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/io/dataset.h"

namespace viewseq {

// One camera of the EPFL multi-view benchmark (Strecha et al. 2008), as in
// ../shared/data/strecha/README.md: K (3 rows), radial distortion (one line), R (3 rows,
// camera-to-world: its columns are the camera axes in the world), camera centre t, and the
// image width and height. A world point X projects to K R^T (X - t).
struct StrechaCamera {
  Camera camera;           // pinhole from K, width and height (zero skew required)
  Rigid3d world_from_cam;  // rotation R, translation t
};

// Throws InputError naming file, line and field (`K`, `distortion`, `R`, `t`, `size`) when a
// line is missing or has the wrong number of values, a value is not finite, the skew or the
// distortion is not zero (neither is supported), R is not a rotation, or the size is not
// two positive integers. `file_name` is used in messages.
StrechaCamera ParseStrechaCamera(const std::string& text, const std::string& file_name);
StrechaCamera ReadStrechaCamera(const std::filesystem::path& path);
std::string FormatStrechaCamera(const StrechaCamera& camera);
void WriteStrechaCamera(const std::filesystem::path& path, const StrechaCamera& camera);

// True when `folder` has `cameras/` and `images/` subfolders (a Strecha scene).
bool IsStrechaScene(const std::filesystem::path& folder);

// Opens a Strecha scene as a dataset of posed images: one frame per `images/*.jpg|png` in name
// order, each with its camera from `cameras/<image name>.camera` (per_frame_cameras) and the
// ground truth pose. `camera` is the first frame's. Throws InputError when an image has no
// camera file (naming it), when the scene has no images, or when a camera file is malformed.
Dataset ReadStrechaScene(const std::filesystem::path& folder);

}  // namespace viewseq
