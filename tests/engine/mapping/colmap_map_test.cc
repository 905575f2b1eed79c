#include "engine/mapping/colmap_map.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/colmap_io.h"
#include "engine/io/dataset_io.h"
#include "engine/mapping/map_io.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

// COLMAP's OPENCV camera, as COLMAP projects (pixel centre of the top-left pixel at 0.5).
constexpr double kParams[8] = {70.0, 72.0, 40.5, 30.25, -0.12, 0.02, 1e-3, -5e-4};

Eigen::Vector2d ColmapProject(const Eigen::Vector3d& x) {
  const double u = x.x() / x.z(), v = x.y() / x.z(), r2 = u * u + v * v;
  const double radial = 1 + kParams[4] * r2 + kParams[5] * r2 * r2;
  const double du = u * radial + 2 * kParams[6] * u * v + kParams[7] * (r2 + 2 * u * u);
  const double dv = v * radial + 2 * kParams[7] * u * v + kParams[6] * (r2 + 2 * v * v);
  return {kParams[0] * du + kParams[2], kParams[1] * dv + kParams[3]};
}

class ColmapMap : public testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("viewseq_colmap_" +
             std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "project" / "images");
    fs::create_directories(root_ / "project" / "sparse" / "0");
    // Three images of a COLMAP model (ids out of name order), twelve points seen by all.
    std::string cameras = "# Camera list\n1 OPENCV 80 60";
    for (double p : kParams) cameras += " " + std::to_string(p);
    cameras += "\n";
    std::string images = "# Image list\n";
    std::string points = "# 3D point list\n";
    const int ids[3] = {5, 2, 9};
    for (int i = 0; i < 3; ++i) {
      const Rigid3d world_from_cam(Eigen::Quaterniond(Eigen::AngleAxisd(
                                       0.05 * i, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
                                   Eigen::Vector3d(0.3 * i, -0.1 * i, 0.05 * i));
      cam_from_world_[i] = world_from_cam.Inverse();
      const Eigen::Quaterniond& q = cam_from_world_[i].rotation;
      const Eigen::Vector3d& t = cam_from_world_[i].translation;
      char line[512];
      std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g 1 f%d.png\n",
                    ids[i], q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z(), i);
      images += line;
      std::string observations;
      for (int p = 0; p < kPoints; ++p) {
        const Eigen::Vector2d uv = ColmapProject(cam_from_world_[i] * Point(p));
        observed_[i][p] = uv;
        std::snprintf(line, sizeof line, "%s%.17g %.17g %d", p ? " " : "", uv.x(), uv.y(), p + 1);
        observations += line;
      }
      images += observations + "\n";
      cv::imwrite((root_ / "project" / "images" / ("f" + std::to_string(i) + ".png")).string(),
                  cv::Mat(60, 80, CV_8UC3, cv::Scalar(30 * i, 60, 90)));
    }
    for (int p = 0; p < kPoints; ++p) {
      char line[256];
      std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g 10 20 30 0.1 5 %d 2 %d 9 %d\n", p + 1,
                    Point(p).x(), Point(p).y(), Point(p).z(), p, p, p);
      points += line;
    }
    WriteFileAtomically(model() / "cameras.txt", cameras);
    WriteFileAtomically(model() / "images.txt", images);
    WriteFileAtomically(model() / "points3D.txt", points);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  static Eigen::Vector3d Point(int p) {
    return {-1.0 + 0.4 * (p % 4), -0.6 + 0.5 * (p / 4), 4.0 + 0.3 * p};
  }
  fs::path model() const { return root_ / "project" / "sparse" / "0"; }

  static constexpr int kPoints = 12;
  fs::path root_;
  Rigid3d cam_from_world_[3];
  Eigen::Vector2d observed_[3][kPoints];
};

TEST_F(ColmapMap, AnImportedModelReprojectsToItsObservationsInThisProgramsCamera) {
  const ColmapImportReport report =
      ImportColmap(model(), root_ / "project" / "images", root_ / "ds", root_ / "map", Progress());
  EXPECT_EQ(report.images, 3);
  EXPECT_EQ(report.points, kPoints);
  const Dataset dataset = ReadDataset(root_ / "ds");
  ASSERT_EQ(dataset.frames.size(), 3u);
  ASSERT_TRUE(dataset.HasGroundTruth());
  const Map map = LoadMap(root_ / "map");
  ASSERT_EQ(map.keyframes.size(), 3u);
  ASSERT_EQ(map.points.size(), static_cast<std::size_t>(kPoints));
  EXPECT_EQ(map.provenance["method"], "colmap");
  for (int i = 0; i < 3; ++i) {
    // Frames in image name order; the dataset's ground truth is the model's pose.
    const Rigid3d world_from_cam = cam_from_world_[i].Inverse();
    EXPECT_LT(
        (dataset.frames[i].world_from_cam_truth->translation - world_from_cam.translation).norm(),
        1e-9);
    const Keyframe& k = map.keyframes[i];
    EXPECT_EQ(k.image_path, dataset.frames[i].image_path);
    for (int p = 0; p < kPoints; ++p) {
      const auto pixel =
          k.camera.Project(k.world_from_cam.Inverse() * map.points[p].point_in_world);
      ASSERT_TRUE(pixel);
      EXPECT_LT((PixelToColmap(*pixel) - observed_[i][p]).norm(), 1e-6) << i << " " << p;
    }
  }
  EXPECT_LT(map.report["figures"]["reprojection_median_px"].get<double>(), 1e-6);
}

TEST_F(ColmapMap, AnExportedMapReadsBackWithEveryPointOnItsObservations) {
  ImportColmap(model(), root_ / "project" / "images", root_ / "ds", root_ / "map", Progress());
  const Map map = LoadMap(root_ / "map");
  int unseen = -1;
  WriteColmapModel(ColmapFromMap(map, &unseen), root_ / "export", false);
  EXPECT_EQ(unseen, 0);
  const ColmapModel back = ReadColmapModel(root_ / "export");
  ASSERT_EQ(back.cameras.size(), 1u);
  EXPECT_EQ(back.cameras[0].model, "OPENCV");
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(back.cameras[0].params[k], kParams[k], 1e-12);
  ASSERT_EQ(back.images.size(), 3u);
  EXPECT_EQ(back.images[0].name, "images/000000.png");
  ASSERT_EQ(back.points.size(), static_cast<std::size_t>(kPoints));
  int checked = 0;
  for (std::size_t p = 0; p < back.points.size(); ++p) {
    const ColmapPoint3D& point = back.points[p];
    EXPECT_LT((point.xyz - Point(static_cast<int>(p))).norm(), 1e-12);
    EXPECT_EQ(point.track.size(), 3u);
    for (const ColmapTrackElement& t : point.track) {
      const ColmapImage& image = *back.FindImage(t.image_id);
      const Camera camera = ColmapCameraToCamera(*back.FindCamera(image.camera_id), "");
      const auto pixel = camera.Project(image.cam_from_world * point.xyz);
      ASSERT_TRUE(pixel);
      const ColmapPoint2D& observation = image.points2d[t.point2d_index];
      EXPECT_EQ(observation.point3d_id, point.id);
      // The read-back camera and pose put the point on its written observation, and that
      // observation is where the source model saw it.
      EXPECT_LT((PixelToColmap(*pixel) - observation.xy).norm(), 1e-6);
      const int frame = static_cast<int>(t.image_id) - 1;
      EXPECT_LT((observation.xy - observed_[frame][p]).norm(), 1e-6);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * kPoints);
}

TEST_F(ColmapMap, ModelsADatasetCannotHoldAreRefusedByName) {
  // A second camera of other intrinsics used by one image.
  std::string cameras = ReadFileToString(model() / "cameras.txt");
  cameras += "2 PINHOLE 80 60 70 70 40 30\n";
  WriteFileAtomically(model() / "cameras.txt", cameras);
  std::string images = ReadFileToString(model() / "images.txt");
  images.replace(images.find(" 1 f1.png"), 9, " 2 f1.png");
  WriteFileAtomically(model() / "images.txt", images);
  InputError e("");
  try {
    ImportColmap(model(), root_ / "project" / "images", root_ / "ds", "", Progress());
    ADD_FAILURE() << "not refused";
  } catch (const InputError& error) {
    e = error;
  }
  EXPECT_EQ(e.field(), "CAMERA_ID");
  EXPECT_NE(std::string(e.what()).find("f1.png"), std::string::npos) << e.what();
  EXPECT_FALSE(fs::exists(root_ / "ds"));
  // An image that is not there.
  images.replace(images.find(" 2 f1.png"), 9, " 1 f7.png");
  WriteFileAtomically(model() / "images.txt", images);
  EXPECT_THROW(ImportColmap(model(), root_ / "project" / "images", root_ / "ds", "", Progress()),
               InputError);
  EXPECT_FALSE(fs::exists(root_ / "ds"));
}

TEST(ColmapExport, OneCameraPerDistinctKeyframeCameraAndTheNearestViewsAsTracks) {
  Map map;
  const Camera a = Camera::Pinhole(80, 60, 60, 60, 39.7, 29.5);
  const Camera b = a.WithDistortion(0.01, 0, 0, 0);
  for (int i = 0; i < 4; ++i) {
    Keyframe k;
    k.id = i;
    k.world_from_cam.translation = Eigen::Vector3d(0, 0, -1.0 * i);  // 0, 1, 2, 3 m back
    k.camera = i == 2 ? b : a;
    k.image_path = "/data/f" + std::to_string(i) + ".png";
    map.keyframes.push_back(k);
  }
  MapPoint near;
  near.point_in_world = Eigen::Vector3d(0.1, 0.1, 3);
  near.observations = 3;
  MapPoint behind;  // behind every camera
  behind.point_in_world = Eigen::Vector3d(0, 0, -10);
  map.points = {near, behind};
  int unseen = 0;
  const ColmapModel model = ColmapFromMap(map, &unseen);
  ASSERT_EQ(model.cameras.size(), 2u);
  EXPECT_EQ(model.images[0].camera_id, 1u);
  EXPECT_EQ(model.images[1].camera_id, 1u);
  EXPECT_EQ(model.images[2].camera_id, 2u);
  EXPECT_EQ(model.images[3].camera_id, 1u);
  EXPECT_EQ(model.cameras[1].model, "OPENCV");
  EXPECT_EQ(model.images[0].name, "/data/f0.png");  // outside the (empty) dataset root
  EXPECT_EQ(unseen, 1);
  ASSERT_EQ(model.points.size(), 1u);
  // Three observations: the three nearest keyframes (0, 1, 2), not the farthest (3).
  ASSERT_EQ(model.points[0].track.size(), 3u);
  for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ(model.points[0].track[t].image_id, t + 1);
  EXPECT_TRUE(model.images[3].points2d.empty());
}

TEST(ColmapExport, AnEquirectangularMapIsRefused) {
  Map map;
  Keyframe k;
  k.camera = Camera::Equirectangular(64, 32);
  map.keyframes.push_back(k);
  EXPECT_THROW(ColmapFromMap(map), InputError);
}

}  // namespace
}  // namespace viewseq
