#include "engine/io/dataset_io.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"
#include "tests/engine/io/test_folder.h"
#include "tests/memory_cap.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 4;

// Writes a small synthetic dataset with every optional part.
Dataset WriteSample(const fs::path& folder, bool optional_parts = true) {
  DatasetWriterOptions options;
  options.camera = Camera::Equirectangular(32, 16);
  options.synthetic = true;
  options.world = "campus";
  options.condition = "overcast";
  options.provenance_json = R"({"seed": 7})";
  DatasetWriter writer(folder, options);
  for (int i = 0; i < kFrames; ++i) {
    DatasetWriterFrame frame;
    frame.timestamp = 0.25 * i;
    frame.image = cv::Mat(16, 32, CV_8UC3, cv::Scalar(10 * i, 20, 30));
    if (optional_parts) {
      frame.labels = cv::Mat(16, 32, CV_8UC1, cv::Scalar(i));
      frame.depth = cv::Mat(16, 32, CV_32FC1, cv::Scalar(1.5f + i));
      frame.depth.at<float>(0, 0) = std::numeric_limits<float>::infinity();
      frame.world_from_cam_truth = WorldFromCamFromHeading(Eigen::Vector3d(2.0 * i, 0, 1.2), 0);
      frame.odometry = OdometrySample{0, 2.0 * i + 0.01, 0.02 * i, 0.001 * i};
    }
    writer.AddFrame(frame);
  }
  EXPECT_EQ(writer.frame_count(), kFrames);
  return writer.Finish();
}

TEST(Dataset, WriterAndReaderRoundTrip) {
  TestFolder folder;
  const Dataset written = WriteSample(folder / "ds");
  const Dataset dataset = ReadDataset(folder / "ds");
  EXPECT_EQ(dataset.root, fs::absolute(folder / "ds"));
  EXPECT_EQ(dataset.camera, Camera::Equirectangular(32, 16));
  ASSERT_EQ(dataset.frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(dataset.synthetic);
  EXPECT_EQ(dataset.world, "campus");
  EXPECT_EQ(dataset.condition, "overcast");
  EXPECT_TRUE(dataset.HasGroundTruth());
  EXPECT_TRUE(dataset.HasOdometry());
  EXPECT_NEAR(dataset.TrajectoryLength(), 6.0, 1e-9);
  for (int i = 0; i < kFrames; ++i) {
    const DatasetFrame& frame = dataset.frames[i];
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.timestamp, 0.25 * i, 1e-9);
    EXPECT_EQ(frame.image_path.filename(), DatasetImageName(i));
    ASSERT_TRUE(frame.label_path && frame.depth_path && frame.odometry);
    EXPECT_NEAR(frame.odometry->x, 2.0 * i + 0.01, 1e-12);
    EXPECT_NEAR(frame.world_from_cam_truth->translation.x(), 2.0 * i, 1e-12);
    const cv::Mat image = cv::imread(frame.image_path.string(), cv::IMREAD_COLOR);
    EXPECT_EQ(image.at<cv::Vec3b>(3, 3), cv::Vec3b(10 * i, 20, 30));
    const cv::Mat labels = cv::imread(frame.label_path->string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(labels.type(), CV_8UC1);
    EXPECT_EQ(labels.at<std::uint8_t>(5, 5), i);
    const cv::Mat depth = cv::imread(frame.depth_path->string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_32FC1);
    EXPECT_FLOAT_EQ(depth.at<float>(4, 4), 1.5f + i);
    EXPECT_TRUE(std::isinf(depth.at<float>(0, 0)));
  }
  EXPECT_EQ(ReadJsonFile(folder / "ds/dataset.json")["provenance"]["seed"], 7);
  EXPECT_EQ(written.frames.size(), dataset.frames.size());
}

TEST(Dataset, MinimalDatasetHasNoOptionalParts) {
  TestFolder folder;
  const Dataset dataset = WriteSample(folder / "plain", false);
  EXPECT_FALSE(dataset.HasGroundTruth());
  EXPECT_FALSE(dataset.HasOdometry());
  EXPECT_FALSE(dataset.frames[0].label_path.has_value());
  EXPECT_FALSE(fs::exists(folder / "plain/odometry.csv"));
  EXPECT_NEAR(dataset.frames[3].timestamp, 0.75, 1e-9);
}

TEST(Dataset, UnfinishedWriterLeavesThePreviousDataset) {
  TestFolder folder;
  WriteSample(folder / "ds");
  {
    DatasetWriterOptions options;
    options.camera = Camera::Equirectangular(32, 16);
    DatasetWriter writer(folder / "ds", options);
    DatasetWriterFrame frame;
    frame.image = cv::Mat(16, 32, CV_8UC3, cv::Scalar(1, 2, 3));
    writer.AddFrame(frame);
    // A frame of the wrong size is refused.
    frame.image = cv::Mat(8, 8, CV_8UC3);
    EXPECT_THROW(writer.AddFrame(frame), InputError);
    // A frame with a different set of parts is refused.
    frame.image = cv::Mat(16, 32, CV_8UC3);
    frame.odometry = OdometrySample{};
    EXPECT_THROW(writer.AddFrame(frame), InputError);
  }
  EXPECT_EQ(ReadDataset(folder / "ds").frames.size(), static_cast<std::size_t>(kFrames));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder.path())) ++entries;
  EXPECT_EQ(entries, 1);  // no staging folder left behind
}

class MalformedDataset : public testing::Test {
 protected:
  void SetUp() override { WriteSample(root()); }
  fs::path root() const { return folder_ / "ds"; }
  void Edit(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = ReadFileToString(root() / name);
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    WriteFileAtomically(root() / name, text);
  }
  InputError Refusal() {
    return CatchInputError([&] { ReadDataset(root()); });
  }
  TestFolder folder_;
};

TEST_F(MalformedDataset, MissingImage) {
  fs::remove(root() / "images" / DatasetImageName(2));
  const InputError error = Refusal();
  EXPECT_EQ(error.file(), (root() / "images" / DatasetImageName(2)).string());
  EXPECT_NE(std::string(error.what()).find("image of frame 2 is missing"), std::string::npos);
}

TEST_F(MalformedDataset, FrameCountDiffersFromTheImages) {
  Edit("dataset.json", "\"frames\": 4", "\"frames\": 3");
  const InputError error = Refusal();
  EXPECT_EQ(error.field(), "frames");
  EXPECT_NE(std::string(error.what()).find("000003.png"), std::string::npos) << error.what();
}

TEST_F(MalformedDataset, AHugeFrameCountTakesNoMemoryBeforeTheImagesAreChecked) {
  // Issue 18, defect 3: "frames": 5000000 took 1.5 GB before the missing image was reported
  // (2e7: std::bad_alloc). The images are checked before anything is allocated for them.
  Edit("dataset.json", "\"frames\": 4", "\"frames\": 20000000");
  InputError error("");
  {
    const test::MemoryCap cap(256ull << 20);
    error = Refusal();
  }
  EXPECT_EQ(error.file(), (root() / "images" / DatasetImageName(4)).string());
  EXPECT_NE(std::string(error.what()).find("image of frame 4 is missing"), std::string::npos)
      << error.what();
}

TEST_F(MalformedDataset, OdometryRowsDifferFromTheFrames) {
  std::string text = ReadFileToString(root() / "odometry.csv");
  text = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  WriteFileAtomically(root() / "odometry.csv", text);
  const InputError error = Refusal();
  EXPECT_EQ(error.file(), (root() / "odometry.csv").string());
  EXPECT_EQ(error.field(), "rows");
  EXPECT_NE(std::string(error.what()).find("3 rows for 4 frames"), std::string::npos);
}

TEST_F(MalformedDataset, MalformedOdometryLine) {
  Edit("odometry.csv", "0.500000,", "0.500000,zz");
  const InputError error = Refusal();
  EXPECT_EQ(error.line(), 4);
  EXPECT_EQ(error.field(), "x");
}

TEST_F(MalformedDataset, GroundTruthTimestampDiffers) {
  Edit("groundtruth.tum", "0.750000 ", "0.760000 ");
  const InputError error = Refusal();
  EXPECT_EQ(error.file(), (root() / "groundtruth.tum").string());
  EXPECT_EQ(error.line(), 5);
  EXPECT_EQ(error.field(), "timestamp");
}

TEST_F(MalformedDataset, UnknownVersionAndBadCamera) {
  Edit("dataset.json", "\"version\": 1", "\"version\": 9");
  InputError error = Refusal();
  EXPECT_EQ(error.field(), "version");
  EXPECT_NE(std::string(error.what()).find("not supported"), std::string::npos);
  Edit("dataset.json", "\"version\": 9", "\"version\": 1");
  Edit("dataset.json", "equirect:32x16", "equirect:32");
  error = Refusal();
  EXPECT_EQ(error.file(), (root() / "dataset.json").string());
  EXPECT_EQ(error.field(), "camera");
}

TEST_F(MalformedDataset, TimestampListShorterThanTheFrames) {
  nlohmann::json json = ReadJsonFile(root() / "dataset.json");
  json["timestamps"].erase(json["timestamps"].size() - 1);
  WriteJsonFileAtomically(root() / "dataset.json", json);
  const InputError error = Refusal();
  EXPECT_EQ(error.field(), "timestamps");
  EXPECT_NE(std::string(error.what()).find("3 entries for 4 frames"), std::string::npos);
}

TEST_F(MalformedDataset, WrongFieldType) {
  Edit("dataset.json", "\"has_labels\": true", "\"has_labels\": \"yes\"");
  const InputError error = Refusal();
  EXPECT_EQ(error.field(), "has_labels");
  EXPECT_NE(std::string(error.what()).find("must be true or false"), std::string::npos);
}

TEST_F(MalformedDataset, NotADatasetAtAll) {
  EXPECT_NE(std::string(CatchInputError([&] { ReadDataset(root() / "images"); }).what())
                .find("neither a dataset"),
            std::string::npos);
  EXPECT_NE(std::string(CatchInputError([&] { ReadDataset(root() / "nothing"); }).what())
                .find("does not exist"),
            std::string::npos);
}

}  // namespace
}  // namespace viewseq
