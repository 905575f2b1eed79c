#include "engine/io/strecha_io.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

const std::filesystem::path kStrecha = std::filesystem::path(VIEWSEQ_SHARED_DATA_DIR) / "strecha";

const char* kCamera =
    "689.87 0 379.7975\n"
    "0 691.04 251.3275\n"
    "0 0 1\n"
    "0 0 0\n"
    "0.14139 0.153155 0.978035\n"
    "0.989608 -0.0479961 -0.135547\n"
    "0.0261821 0.987036 -0.15835\n"
    "-17.6081 -3.12802 0.014307\n"
    "768 512\n";

TEST(Strecha, ParsesACameraFile) {
  const StrechaCamera camera = ParseStrechaCamera(kCamera, "0000.jpg.camera");
  EXPECT_EQ(camera.camera.width(), 768);
  EXPECT_EQ(camera.camera.height(), 512);
  EXPECT_DOUBLE_EQ(camera.camera.fx(), 689.87);
  EXPECT_DOUBLE_EQ(camera.camera.cy(), 251.3275);
  EXPECT_EQ(camera.world_from_cam.translation, Eigen::Vector3d(-17.6081, -3.12802, 0.014307));
  // The columns of R are the camera axes in the world: the camera's z axis is R's third column.
  const Eigen::Vector3d forward = camera.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_LT((forward - Eigen::Vector3d(0.978035, -0.135547, -0.15835)).norm(), 1e-4);
}

TEST(Strecha, RoundTrip) {
  TestFolder folder;
  const StrechaCamera camera = ParseStrechaCamera(kCamera, "in");
  WriteStrechaCamera(folder / "c.camera", camera);
  const StrechaCamera back = ReadStrechaCamera(folder / "c.camera");
  EXPECT_EQ(back.camera, camera.camera);
  EXPECT_LT(back.world_from_cam.rotation.angularDistance(camera.world_from_cam.rotation), 1e-12);
  EXPECT_LT((back.world_from_cam.translation - camera.world_from_cam.translation).norm(), 1e-12);
}

TEST(Strecha, RefusesMalformedInput) {
  auto expect = [](const std::string& text, int line, const std::string& field,
                   const std::string& words) {
    const InputError error = CatchInputError([&] { ParseStrechaCamera(text, "x.camera"); });
    EXPECT_EQ(error.file(), "x.camera");
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_EQ(error.field(), field) << error.what();
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  };
  std::string text = kCamera;
  expect(text.substr(0, text.rfind("768")), 9, "size", "expected 9 lines");
  std::string bad = text;
  bad.replace(bad.find("691.04"), 6, "inf");
  expect(bad, 2, "K", "not a finite number");
  bad = text;
  bad.replace(bad.find("0.14139"), 7, "0.94139");
  expect(bad, 5, "R", "is not a rotation");
  bad = text;
  bad.replace(bad.find("0 0 0\n"), 6, "0.1 0 0\n");
  expect(bad, 4, "distortion", "not supported");
  bad = text;
  bad.replace(bad.find("-3.12802 "), 9, "");
  expect(bad, 8, "t", "expected 3 values");
  bad = text;
  bad.replace(bad.find("768 512"), 7, "768 -5");
  expect(bad, 9, "size", "outside");
}

TEST(Strecha, CastleOpensAsNineteenPosedImages) {
  const Dataset dataset = ReadDataset(kStrecha / "castle-P19");
  ASSERT_EQ(dataset.frames.size(), 19u);
  EXPECT_EQ(dataset.per_frame_cameras.size(), 19u);
  EXPECT_TRUE(dataset.HasGroundTruth());
  EXPECT_FALSE(dataset.HasOdometry());
  EXPECT_EQ(dataset.CameraOf(3).width(), 768);
  EXPECT_EQ(dataset.frames[4].image_path.filename(), "0004.jpg");
  // The courtyard walk is tens of metres long.
  EXPECT_GT(dataset.TrajectoryLength(), 10.0);
  EXPECT_LT(dataset.TrajectoryLength(), 200.0);
}

TEST(Strecha, SceneWithoutCameraFileIsRefused) {
  TestFolder folder;
  std::filesystem::create_directories(folder / "scene/images");
  std::filesystem::create_directories(folder / "scene/cameras");
  WriteFileAtomically(folder / "scene/images/0000.jpg", std::string("x"));
  const InputError error = CatchInputError([&] { ReadDataset(folder / "scene"); });
  EXPECT_NE(std::string(error.what()).find("missing camera file"), std::string::npos);
  EXPECT_NE(error.file().find("0000.jpg.camera"), std::string::npos);
}

TEST(Strecha, ACameraFileOfAnotherSizeThanItsImageIsRefused) {
  // Issue 18, defect 6: a camera file of 1024x768 beside an image of 768x512 was accepted
  // and stored, so every ray of that frame was wrong.
  for (const std::string extension : {".jpg", ".png"}) {
    TestFolder folder;
    std::filesystem::create_directories(folder / "scene/images");
    const std::string image = "0000" + extension;
    ASSERT_TRUE(cv::imwrite((folder / "scene/images" / image).string(),
                            cv::Mat(512, 768, CV_8UC3, cv::Scalar(90, 120, 150))));
    std::string camera = kCamera;
    camera.replace(camera.find("768 512"), 7, "1024 768");
    WriteFileAtomically(folder / "scene/cameras" / (image + ".camera"), camera);
    const InputError error = CatchInputError([&] { ReadDataset(folder / "scene"); });
    EXPECT_EQ(error.field(), "size");
    EXPECT_NE(error.file().find(image + ".camera"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what())
                  .find("the camera is 1024x768 but its image '" + image + "' is 768x512"),
              std::string::npos)
        << error.what();
    // The right size opens.
    WriteFileAtomically(folder / "scene/cameras" / (image + ".camera"), std::string(kCamera));
    EXPECT_EQ(ReadDataset(folder / "scene").frames.size(), 1u);
  }
}

}  // namespace
}  // namespace viewseq
