#pragma once

#include <nlohmann/json.hpp>

#include "engine/geometry/camera.h"
#include "engine/io/json_util.h"

namespace viewseq {

// The one JSON form of a camera, shared by map folders (map.json) and route packages
// (manifest.json): {"model": "pinhole" | "equirectangular", "width", "height"} and for a
// pinhole camera "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"; "spec" (Camera::ToString())
// is informative and not read back (docs/formats.md, "Camera").
nlohmann::json CameraToJson(const Camera& camera);

// Reads that form. Also reads what older files wrote: the distortion as an array
// "distortion_k1_k2_p1_p2" (route packages 1.0); "description" and "spec" are ignored. Throws
// InputError naming the file and field: unknown model, sizes that are not positive or above
// kMaxImagePixels, focal lengths that are not positive, non-finite numbers.
Camera CameraFromJson(const JsonView& view);

}  // namespace viewseq
