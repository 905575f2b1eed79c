#include "engine/io/sequence_import.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

cv::Mat Panorama(int i, int width = 64, int height = 32) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(20 * i % 255, 100, 200));
  cv::rectangle(image, cv::Rect(i % width, 4, 8, 8), cv::Scalar(255, 255, 255), -1);
  return image;
}

void WriteImages(const fs::path& folder, int count, int width = 64, int height = 32) {
  fs::create_directories(folder);
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "img_%03d.png", i);
    ASSERT_TRUE(cv::imwrite((folder / name).string(), Panorama(i, width, height)));
  }
}

TEST(ImportImages, AFolderOfPanoramasBecomesAnEquirectangularDatasetWithItsTimes) {
  TestFolder folder;
  WriteImages(folder / "pano", 6);
  SequenceImportOptions options;
  options.rate_hz = 2;
  options.start_time_s = 100;
  options.every_s = 1.0;  // every second image
  const ImportReport report =
      ImportImageFolder(folder / "pano", folder / "ds", options, Progress());
  EXPECT_EQ(report.frames_seen, 6);
  EXPECT_EQ(report.frames_written, 3);
  const Dataset dataset = ReadDataset(folder / "ds");
  EXPECT_EQ(dataset.camera.ToString(), "equirect:64x32");
  ASSERT_EQ(dataset.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(dataset.frames[1].timestamp, 101.0);
  EXPECT_DOUBLE_EQ(dataset.frames[2].timestamp, 102.0);
  EXPECT_FALSE(dataset.HasOdometry());
  // The images are the source images, in name order.
  const cv::Mat written = cv::imread(dataset.frames[2].image_path.string());
  EXPECT_EQ(cv::norm(written, Panorama(4), cv::NORM_INF), 0);
}

TEST(ImportImages, ImagesThatAreNotTwoToOneOrOfAnotherSizeAreRefusedByName) {
  TestFolder folder;
  WriteImages(folder / "pinhole", 2, 64, 48);
  const InputError e = CatchInputError(
      [&] { ImportImageFolder(folder / "pinhole", folder / "ds", {}, Progress()); });
  EXPECT_EQ(e.field(), "size");
  EXPECT_NE(e.file().find("img_000.png"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("not 2:1"), std::string::npos);
  // With a camera they import; an image of another size is named.
  SequenceImportOptions options;
  options.camera = Camera::PinholeFromHfov(64, 48, 60);
  EXPECT_EQ(
      ImportImageFolder(folder / "pinhole", folder / "ds", options, Progress()).frames_written, 2);
  ASSERT_TRUE(cv::imwrite((folder / "pinhole" / "img_009.png").string(), Panorama(1, 32, 16)));
  const InputError other = CatchInputError(
      [&] { ImportImageFolder(folder / "pinhole", folder / "ds2", options, Progress()); });
  EXPECT_EQ(other.field(), "size");
  EXPECT_NE(other.file().find("img_009.png"), std::string::npos);
  EXPECT_FALSE(fs::exists(folder / "ds2"));
}

TEST(ImportImages, OdometryIsInterpolatedToTheFramesAndChoosesThemByDistance) {
  TestFolder folder;
  WriteImages(folder / "pano", 10);
  // 1 m/s along x, turning at 0.1 rad/s, logged at 0.5 s; frames at 10 Hz from t = 0.
  std::string csv = "timestamp,x,y,yaw\n";
  for (int i = 0; i <= 4; ++i) {
    char row[96];
    std::snprintf(row, sizeof row, "%.1f,%.1f,0,%.2f\n", 0.5 * i, 0.5 * i, 0.05 * i);
    csv += row;
  }
  WriteFileAtomically(folder / "odo.csv", csv);
  SequenceImportOptions options;
  options.rate_hz = 10;
  options.odometry = folder / "odo.csv";
  ImportImageFolder(folder / "pano", folder / "all", options, Progress());
  const Dataset all = ReadDataset(folder / "all");
  ASSERT_EQ(all.frames.size(), 10u);
  ASSERT_TRUE(all.frames[3].odometry);
  EXPECT_NEAR(all.frames[3].odometry->x, 0.3, 1e-12);
  EXPECT_NEAR(all.frames[3].odometry->yaw, 0.03, 1e-12);
  // Every 0.25 m: frames 0, 3 (0.3 m), 6 (0.6 m), 9 (0.9 m).
  options.every_m = 0.25;
  ImportImageFolder(folder / "pano", folder / "spaced", options, Progress());
  const Dataset spaced = ReadDataset(folder / "spaced");
  ASSERT_EQ(spaced.frames.size(), 4u);
  EXPECT_NEAR(spaced.frames[1].timestamp, 0.3, 1e-9);
  EXPECT_NEAR(spaced.frames[3].odometry->x, 0.9, 1e-9);
}

TEST(ImportImages, APoseLogOutsideTheFramesTimesIsRefusedAndPartialOverlapDropsFrames) {
  TestFolder folder;
  WriteImages(folder / "pano", 4);
  WriteFileAtomically(folder / "late.csv", std::string("timestamp,x,y,yaw\n50,0,0,0\n60,1,0,0\n"));
  SequenceImportOptions options;
  options.odometry = folder / "late.csv";
  const InputError e = CatchInputError(
      [&] { ImportImageFolder(folder / "pano", folder / "ds", options, Progress()); });
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_NE(e.file().find("late.csv"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("does not overlap the frames' 0.000-3.000 s"),
            std::string::npos)
      << e.what();
  EXPECT_FALSE(fs::exists(folder / "ds"));
  // Frames at 49, 50, 51 and 52 s against a log of 50-51 s: the two inside are kept.
  WriteFileAtomically(folder / "part.csv", std::string("timestamp,x,y,yaw\n50,0,0,0\n51,1,0,0\n"));
  options.odometry = folder / "part.csv";
  options.start_time_s = 49;
  const ImportReport report =
      ImportImageFolder(folder / "pano", folder / "ds", options, Progress());
  EXPECT_EQ(report.frames_written, 2);
  EXPECT_EQ(report.frames_outside_log, 2);
}

TEST(ImportGps, FixesBecomeLocalEastNorthMetresWithHeadingOrDirectionOfTravel) {
  const std::string text =
      "timestamp,lat,lon\n"
      "0,48.0,11.0\n"
      "1,48.0001,11.0\n"
      "2,48.0001,11.0001\n"
      "3,48.0001,11.0001\n";
  const auto poses = GpsToLocalPoses(ParseGpsCsv(text, "gps.csv"));
  ASSERT_EQ(poses.size(), 4u);
  EXPECT_EQ(poses[0].x, 0);
  EXPECT_EQ(poses[0].y, 0);
  // 1e-4 degrees of latitude at 48 degrees: 11.119 m north (WGS84 meridian arc).
  EXPECT_NEAR(poses[1].y, 11.119, 0.002);
  EXPECT_NEAR(poses[1].x, 0, 1e-3);
  // 1e-4 degrees of longitude at 48 degrees: 7.463 m east.
  EXPECT_NEAR(poses[2].x, 7.463, 0.002);
  EXPECT_NEAR(poses[0].yaw, kPi / 2, 1e-3);  // driving north
  EXPECT_NEAR(poses[1].yaw, 0, 1e-3);        // then east
  EXPECT_NEAR(poses[3].yaw, 0, 1e-3);        // standing: the last direction
  const auto headed =
      GpsToLocalPoses(ParseGpsCsv("timestamp,lat,lon,heading\n0,48,11,90\n1,48,11,180\n", "g"));
  EXPECT_NEAR(headed[0].yaw, 0, 1e-12);         // compass 90 = east
  EXPECT_NEAR(headed[1].yaw, -kPi / 2, 1e-12);  // compass 180 = south
}

TEST(ImportGps, BadFixesAreRefusedWithLineAndField) {
  auto refused = [](const std::string& text) {
    return CatchInputError([&] { ParseGpsCsv(text, "gps.csv"); });
  };
  EXPECT_EQ(refused("time,lat,lon\n0,1,2\n").field(), "header");
  InputError e = refused("timestamp,lat,lon\n0,91,2\n");
  EXPECT_EQ(e.field(), "lat");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(refused("timestamp,lat,lon\n0,1,200\n").field(), "lon");
  EXPECT_EQ(refused("timestamp,lat,lon\n0,1\n").field(), "lon");
  EXPECT_EQ(refused("timestamp,lat,lon\n1,1,1\n0,1,1\n").field(), "timestamp");
  EXPECT_EQ(refused("timestamp,lat,lon,heading\n0,1,1,north\n").field(), "heading");
  EXPECT_EQ(refused("timestamp,lat,lon\n").field(), "timestamp");
}

TEST(ImportGps, AGpsLogGivesTheDatasetItsOdometry) {
  TestFolder folder;
  WriteImages(folder / "pano", 3);
  WriteFileAtomically(folder / "gps.csv",
                      std::string("timestamp,lat,lon\n0,48.0,11.0\n2,48.0,11.0002\n"));
  SequenceImportOptions options;
  options.gps = folder / "gps.csv";
  ImportImageFolder(folder / "pano", folder / "ds", options, Progress());
  const Dataset dataset = ReadDataset(folder / "ds");
  ASSERT_TRUE(dataset.HasOdometry());
  EXPECT_NEAR(dataset.frames[1].odometry->x, 7.463, 0.002);
  EXPECT_NEAR(dataset.frames[1].odometry->yaw, 0, 1e-3);
}

TEST(ImportVideo, FramesAreChosenByTimeStep) {
  TestFolder folder;
  const fs::path video = folder / "walk.avi";
  cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5.0,
                         cv::Size(64, 32));
  if (!writer.isOpened()) GTEST_SKIP() << "OpenCV cannot write MJPG .avi here";
  for (int i = 0; i < 10; ++i) writer.write(Panorama(i * 5));
  writer.release();
  SequenceImportOptions options;
  options.every_s = 0.4;  // every second frame at 5 fps
  const ImportReport report = ImportVideo(video, folder / "ds", options, Progress());
  EXPECT_EQ(report.frames_seen, 10);
  EXPECT_EQ(report.frames_written, 5);
  const Dataset dataset = ReadDataset(folder / "ds");
  EXPECT_EQ(dataset.camera.ToString(), "equirect:64x32");
  ASSERT_EQ(dataset.frames.size(), 5u);
  EXPECT_NEAR(dataset.frames[4].timestamp, 1.6, 1e-9);
  // The frame written is the video's frame 8 (the square is at x = 40), within JPEG's error.
  const cv::Mat frame = cv::imread(dataset.frames[4].image_path.string());
  EXPECT_LT(cv::norm(frame, Panorama(40), cv::NORM_L1) / frame.total(), 12.0);
  EXPECT_GT(cv::norm(frame, Panorama(35), cv::NORM_L1) / frame.total(), 12.0);

  WriteFileAtomically(folder / "junk.mp4", std::string("not a video"));
  const InputError e =
      CatchInputError([&] { ImportVideo(folder / "junk.mp4", folder / "ds2", {}, Progress()); });
  EXPECT_NE(e.file().find("junk.mp4"), std::string::npos);
}

// A EuRoC/ASL folder as the benchmark lays it out (its sensor.yaml with %YAML, comments and a
// T_BS matrix over several lines).
void WriteEuroc(const fs::path& root, const std::string& distortion_model) {
  const fs::path cam = root / "mav0" / "cam0";
  fs::create_directories(cam / "data");
  std::string csv = "#timestamp [ns],filename\n";
  for (int i = 0; i < 4; ++i) {
    const std::string stamp = std::to_string(1403636579763555584LL + i * 50000000LL);
    csv += stamp + "," + stamp + ".png\n";
    cv::Mat gray(30, 40, CV_8UC1, cv::Scalar(10 * i));
    cv::imwrite((cam / "data" / (stamp + ".png")).string(), gray);
  }
  WriteFileAtomically(cam / "data.csv", csv);
  WriteFileAtomically(cam / "sensor.yaml",
                      "%YAML:1.0\n"
                      "sensor_type: camera\n"
                      "comment: VI-Sensor cam0 (MT9M034)\n"
                      "# Sensor extrinsics wrt. the body-frame.\n"
                      "T_BS:\n"
                      "  cols: 4\n"
                      "  rows: 4\n"
                      "  data: [0.0, -1.0, 0.0, 0.1,\n"
                      "         1.0, 0.0, 0.0, 0.2,\n"
                      "         0.0, 0.0, 1.0, 0.3,\n"
                      "         0.0, 0.0, 0.0, 1.0]\n"
                      "rate_hz: 20\n"
                      "resolution: [40, 30]\n"
                      "camera_model: pinhole\n"
                      "intrinsics: [45.8, 45.7, 19.5, 14.25] #fu, fv, cu, cv\n"
                      "distortion_model: " +
                          distortion_model +
                          "\n"
                          "distortion_coefficients: [-0.28, 0.07, 0.0002, 1.8e-05]\n");
  const fs::path truth = root / "mav0" / "state_groundtruth_estimate0";
  fs::create_directories(truth);
  // The body moves 1 m along x per 0.1 s from the first image on; logged at 10 Hz.
  std::string gt =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x, "
      "b_w_RS_S_y, b_w_RS_S_z, b_a_RS_S_x, b_a_RS_S_y, b_a_RS_S_z\n";
  for (int i = 0; i < 2; ++i) {
    gt += std::to_string(1403636579763555584LL + i * 100000000LL) + "," + std::to_string(i) +
          ",0,0,1,0,0,0,10,0,0,0,0,0,0,0,0\n";
  }
  WriteFileAtomically(truth / "data.csv", gt);
}

TEST(ImportEuroc, TheCameraAndTheInterpolatedGroundTruthAreRead) {
  TestFolder folder;
  WriteEuroc(folder.path(), "radial-tangential");
  const ImportReport report = ImportEuroc(folder.path(), folder / "ds", {}, Progress());
  // Images 0-2 lie inside the 0.1 s of ground truth, image 3 (0.15 s) outside.
  EXPECT_EQ(report.frames_written, 3);
  EXPECT_EQ(report.frames_outside_log, 1);
  const Dataset dataset = ReadDataset(folder / "ds");
  EXPECT_EQ(dataset.camera.ToString(), Camera::Pinhole(40, 30, 45.8, 45.7, 19.5, 14.25)
                                           .WithDistortion(-0.28, 0.07, 0.0002, 1.8e-05)
                                           .ToString());
  ASSERT_TRUE(dataset.HasGroundTruth());
  // world_from_cam = world_from_body * T_BS: the camera centre is the body's plus (0.1, 0.2,
  // 0.3); at 0.05 s the body is at x = 0.5.
  const Rigid3d& pose = *dataset.frames[1].world_from_cam_truth;
  EXPECT_NEAR(pose.translation.x(), 0.6, 1e-6);
  EXPECT_NEAR(pose.translation.y(), 0.2, 1e-9);
  EXPECT_NEAR(pose.translation.z(), 0.3, 1e-9);
  EXPECT_NEAR((pose.RotationMatrix() * Eigen::Vector3d::UnitX()).y(), 1.0, 1e-9);
  EXPECT_NEAR(dataset.frames[1].timestamp - dataset.frames[0].timestamp, 0.05, 2e-6);
  // The grey images became BGR of the camera's size.
  EXPECT_EQ(cv::imread(dataset.frames[2].image_path.string()).at<cv::Vec3b>(0, 0),
            cv::Vec3b(20, 20, 20));
}

TEST(ImportEuroc, AnUnsupportedDistortionModelIsNamed) {
  TestFolder folder;
  WriteEuroc(folder.path(), "equidistant");
  const InputError e =
      CatchInputError([&] { ImportEuroc(folder.path(), folder / "ds", {}, Progress()); });
  EXPECT_EQ(e.field(), "distortion_model");
  EXPECT_NE(e.file().find("sensor.yaml"), std::string::npos);
  EXPECT_EQ(e.line(), 16);
  EXPECT_FALSE(fs::exists(folder / "ds"));
}

TEST(ImportTum, RgbImagesGetTheGroundTruthInterpolatedToTheirTimes) {
  TestFolder folder;
  fs::create_directories(folder / "rgb");
  std::string rgb = "# color images\n# timestamp filename\n";
  for (int i = 0; i < 3; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "rgb/1305031102.%d.png", i);
    cv::imwrite((folder / name).string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3)));
    char line[96];
    std::snprintf(line, sizeof line, "%.1f %s\n", 1305031102.0 + 0.1 * i, name);
    rgb += line;
  }
  WriteFileAtomically(folder / "rgb.txt", rgb);
  WriteFileAtomically(folder / "groundtruth.txt",
                      std::string("# ground truth trajectory\n"
                                  "1305031102.05 0 0 0 0 0 0 1\n"
                                  "1305031102.25 2 0 0 0 0 0.7071067811865476 "
                                  "0.7071067811865476\n"));
  SequenceImportOptions options;
  EXPECT_THROW(ImportTumRgbd(folder.path(), folder / "ds", options, Progress()), OptionsError);
  options.camera = Camera::Pinhole(32, 24, 30, 30, 15.5, 11.5);
  const ImportReport report = ImportTumRgbd(folder.path(), folder / "ds", options, Progress());
  EXPECT_EQ(report.frames_written, 2);  // the first image is before the ground truth
  const Dataset dataset = ReadDataset(folder / "ds");
  ASSERT_EQ(dataset.frames.size(), 2u);
  const Rigid3d& pose = *dataset.frames[0].world_from_cam_truth;  // at .1: a quarter of the way
  EXPECT_NEAR(pose.translation.x(), 0.5, 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(pose.rotation).angle() * 180 / kPi, 22.5, 1e-4);
}

}  // namespace
}  // namespace viewseq
