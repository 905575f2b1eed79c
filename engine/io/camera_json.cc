#include "engine/io/camera_json.h"

#include <cstdint>
#include <string>

namespace viewseq {

nlohmann::json CameraToJson(const Camera& camera) {
  nlohmann::json j = {
      {"model", camera.model() == CameraModel::kEquirectangular ? "equirectangular" : "pinhole"},
      {"width", camera.width()},
      {"height", camera.height()}};
  if (camera.model() == CameraModel::kPinhole) {
    j["fx"] = camera.fx();
    j["fy"] = camera.fy();
    j["cx"] = camera.cx();
    j["cy"] = camera.cy();
    j["k1"] = camera.k1();
    j["k2"] = camera.k2();
    j["p1"] = camera.p1();
    j["p2"] = camera.p2();
  }
  j["spec"] = camera.ToString();
  return j;
}

Camera CameraFromJson(const JsonView& view) {
  const std::string model = view.String("model");
  const int width = view.Int("width");
  const int height = view.Int("height");
  if (width <= 0 || height <= 0) view.Fail("width", "image size must be positive");
  if (std::int64_t{width} * height > kMaxImagePixels) {
    view.Fail("width", "image size " + std::to_string(width) + "x" + std::to_string(height) +
                           " exceeds 8192x4096 pixels");
  }
  if (model == "equirectangular") return Camera::Equirectangular(width, height);
  if (model != "pinhole") view.Fail("model", "must be 'pinhole' or 'equirectangular'");
  const double fx = view.Double("fx"), fy = view.Double("fy");
  if (fx <= 0 || fy <= 0) view.Fail("fx", "focal lengths must be positive");
  Camera camera = Camera::Pinhole(width, height, fx, fy, view.Double("cx"), view.Double("cy"));
  double k1 = view.DoubleOr("k1", 0), k2 = view.DoubleOr("k2", 0);
  double p1 = view.DoubleOr("p1", 0), p2 = view.DoubleOr("p2", 0);
  if (view.Has("distortion_k1_k2_p1_p2")) {
    const JsonView d = view.Array("distortion_k1_k2_p1_p2");
    if (d.size() != 4) d.Fail("must hold 4 numbers");
    k1 = d.DoubleAt(0);
    k2 = d.DoubleAt(1);
    p1 = d.DoubleAt(2);
    p2 = d.DoubleAt(3);
  }
  if (k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0) camera = camera.WithDistortion(k1, k2, p1, p2);
  return camera;
}

}  // namespace viewseq
