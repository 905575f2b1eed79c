#include "engine/io/camera_json.h"

#include <gtest/gtest.h>

#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

Camera RoundTrip(const Camera& camera) {
  const nlohmann::json j = CameraToJson(camera);
  return CameraFromJson(JsonView(j, "camera.json"));
}

TEST(CameraJson, RoundTripsPinholeWithDistortionAndEquirectangular) {
  const Camera pinhole = Camera::Pinhole(640, 480, 500.5, 501.25, 319.5, 239.75)
                             .WithDistortion(-0.1, 0.02, 1e-3, -2e-3);
  EXPECT_TRUE(RoundTrip(pinhole) == pinhole);
  const Camera panorama = Camera::Equirectangular(1024, 512);
  EXPECT_TRUE(RoundTrip(panorama) == panorama);
  const nlohmann::json j = CameraToJson(pinhole);
  EXPECT_EQ(j.at("spec"), pinhole.ToString());
  EXPECT_FALSE(j.contains("distortion_k1_k2_p1_p2"));
}

TEST(CameraJson, ReadsTheDistortionArrayOfOlderPackages) {
  const nlohmann::json j = {
      {"model", "pinhole"}, {"width", 320},  {"height", 240},
      {"fx", 250.0},        {"fy", 250.0},   {"cx", 159.5},
      {"cy", 119.5},        {"spec", "old"}, {"distortion_k1_k2_p1_p2", {0.1, 0.0, 0.0, 0.0}}};
  const Camera camera = CameraFromJson(JsonView(j, "manifest.json", "camera"));
  EXPECT_DOUBLE_EQ(camera.k1(), 0.1);
  EXPECT_TRUE(camera.HasDistortion());
}

TEST(CameraJson, RefusesBadCamerasNamingTheField) {
  auto field_of = [](nlohmann::json j) {
    return CatchInputError([&] { CameraFromJson(JsonView(j, "map.json", "camera")); }).field();
  };
  const nlohmann::json good = CameraToJson(Camera::Pinhole(320, 240, 250, 250, 159.5, 119.5));
  nlohmann::json j = good;
  j["model"] = "fisheye";
  EXPECT_EQ(field_of(j), "camera.model");
  j = good;
  j["fx"] = -1.0;
  EXPECT_EQ(field_of(j), "camera.fx");
  j = good;
  j["width"] = 100000;
  j["height"] = 100000;
  EXPECT_EQ(field_of(j), "camera.width");
  j = good;
  j.erase("cy");
  EXPECT_EQ(field_of(j), "camera.cy");
  j = good;
  j["distortion_k1_k2_p1_p2"] = {0.1, 0.2};
  EXPECT_EQ(field_of(j), "camera.distortion_k1_k2_p1_p2");
}

}  // namespace
}  // namespace viewseq
