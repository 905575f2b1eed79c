#include "engine/recognition/object_recognizer.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/rng.h"
#include "engine/recognition/training_set.h"

namespace viewseq {
namespace {

// A synthetic scene: sky band on top, a textured green tree blob, a pink-grey building
// with window grid, grey road at the bottom. Returns colour and label images.
void MakeScene(std::uint64_t seed, cv::Mat& image, cv::Mat& labels) {
  Rng rng = MakeRng(seed);
  std::uniform_int_distribution<int> jitter(-15, 15);
  const int w = 160, h = 120;
  image.create(h, w, CV_8UC3);
  labels.create(h, w, CV_8UC1);
  const int horizon = 60 + jitter(rng) / 3;
  const int building_x = 70 + jitter(rng);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      cv::Vec3b c;
      ObjectClass l;
      if (y >= horizon + 20) {
        const int g = 110 + (rng() % 10);
        c = cv::Vec3b(g, g, g);
        l = ObjectClass::kUniform;
      } else if (x >= building_x && x < building_x + 60 && y >= 20) {
        const bool window = ((x / 6) % 2 == 0) && ((y / 8) % 2 == 0);
        c = window ? cv::Vec3b(60, 50, 40) : cv::Vec3b(150, 160, 200);
        l = ObjectClass::kBuilding;
      } else if (x < 50 && y >= 15) {
        const int v = rng() % 80;
        c = cv::Vec3b(20 + v / 4, 80 + v, 30 + v / 3);
        l = ObjectClass::kTree;
      } else if (y < horizon + 20) {
        c = cv::Vec3b(230, 200 - y / 3, 150);
        l = ObjectClass::kSky;
      }
      image.at<cv::Vec3b>(y, x) = c;
      labels.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(l);
    }
  }
}

WindowTrainingSet MakeSet(int images, std::uint64_t seed) {
  WindowTrainingSet set;
  set.grid = WindowGrid(160, 120, 10);
  for (int i = 0; i < images; ++i) {
    cv::Mat image, labels;
    MakeScene(seed + i, image, labels);
    AddLabelledImage(set, image, labels, "scene" + std::to_string(i));
  }
  return set;
}

TEST(PhotometricJitter, IdentityGreyAndReproducible) {
  cv::Mat image, labels;
  MakeScene(3, image, labels);
  PhotometricJitter none;
  none.exposure_min = none.exposure_max = 1.0;
  none.white_balance = 0;
  none.saturation_min = none.saturation_max = 1.0;
  cv::Mat same = JitterImage(image, none, 1);
  cv::Mat diff;
  cv::absdiff(same, image, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  EXPECT_LE(max_diff, 1.0);  // rounding only
  PhotometricJitter grey = none;
  grey.saturation_max = grey.saturation_min = 0;
  const cv::Mat g = JitterImage(image, grey, 1);
  for (int y = 0; y < g.rows; y += 7) {
    for (int x = 0; x < g.cols; x += 7) {
      const cv::Vec3b p = g.at<cv::Vec3b>(y, x);
      EXPECT_LE(std::abs(p[0] - p[2]), 1);
      EXPECT_LE(std::abs(p[1] - p[2]), 1);
    }
  }
  const PhotometricJitter wide;
  const cv::Mat a = JitterImage(image, wide, 7), b = JitterImage(image, wide, 7);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a, JitterImage(image, wide, 8), cv::NORM_L1), 0.0);
  PhotometricJitter bad;
  bad.exposure_min = 2;
  bad.exposure_max = 1;
  EXPECT_THROW(JitterImage(image, bad, 1), OptionsError);
}

TEST(PhotometricJitter, BlurSoftensEdgesAndLeavesTheOtherDrawsAlone) {
  cv::Mat image, labels;
  MakeScene(3, image, labels);
  const PhotometricJitter sharp;
  PhotometricJitter soft = sharp;
  soft.blur_sigma_max_px = 3.0;
  const cv::Mat a = JitterImage(image, sharp, 11), b = JitterImage(image, soft, 11);
  // The photometric draws come first, so the blurred copy is the same copy, softened.
  auto edge_energy = [](const cv::Mat& m) {
    cv::Mat grey, dx;
    cv::cvtColor(m, grey, cv::COLOR_BGR2GRAY);
    cv::Sobel(grey, dx, CV_32F, 1, 0);
    return cv::norm(dx, cv::NORM_L1);
  };
  EXPECT_LT(edge_energy(b), 0.95 * edge_energy(a));
  EXPECT_LT(std::abs(cv::mean(a)[1] - cv::mean(b)[1]), 1.0);
  PhotometricJitter bad;
  bad.blur_sigma_max_px = -1;
  EXPECT_THROW(JitterImage(image, bad, 1), OptionsError);
}

TEST(WindowGrid, TilesFromTheTopLeft) {
  const WindowGrid grid(65, 40, 16);
  EXPECT_EQ(grid.cols(), 4);
  EXPECT_EQ(grid.rows(), 2);
  EXPECT_EQ(grid.WindowRect(5), cv::Rect(16, 16, 16, 16));
  EXPECT_EQ(WindowGrid::FromJson(grid.ToJson(), "x"), grid);
  EXPECT_THROW(WindowGrid::FromJson(nlohmann::json{{"image_width", 10}}, "g.json"), InputError);
}

TEST(TrainingSet, MajorityNeedsSixtyPercent) {
  const WindowGrid grid(20, 10, 10);
  cv::Mat labels(10, 20, CV_8UC1, cv::Scalar(static_cast<int>(ObjectClass::kSky)));
  // Left window: 60 % tree (kept as tree). Right window: 50 % building (skipped).
  labels(cv::Rect(0, 0, 10, 6)).setTo(static_cast<int>(ObjectClass::kTree));
  labels(cv::Rect(10, 0, 10, 5)).setTo(static_cast<int>(ObjectClass::kBuilding));
  const auto classes = MajorityWindowLabels(labels, grid, 0.6);
  ASSERT_EQ(classes.size(), 2u);
  EXPECT_EQ(classes[0], ObjectClass::kTree);
  EXPECT_EQ(classes[1], ObjectClass::kVoid);
}

TEST(WindowFeatures, DimensionAndMeans) {
  FeatureOptions options;
  const WindowGrid grid(20, 20, 10);
  cv::Mat image(20, 20, CV_8UC3, cv::Scalar(255, 0, 0));  // blue (BGR)
  const auto f = ComputeWindowFeatures(image, grid, options);
  ASSERT_EQ(f.size(), 4u);
  ASSERT_EQ(static_cast<int>(f[0].size()), options.Dimension());
  EXPECT_NEAR(f[0][0], 0.0, 1e-9);  // r
  EXPECT_NEAR(f[0][2], 1.0, 1e-9);  // b
  EXPECT_NEAR(f[0][3], 0.0, 1e-9);  // no edges in a flat image
  EXPECT_EQ(FeatureOptions::PaperOnly().Dimension(), 4);
  EXPECT_THROW(ComputeWindowFeatures(cv::Mat(21, 20, CV_8UC3), grid, options), InputError);
}

TEST(ObjectRecognizer, RecognisesSyntheticScenesOnHeldOutImages) {
  const WindowTrainingSet train = MakeSet(6, 100);
  const WindowTrainingSet test = MakeSet(4, 900);
  const auto counts = train.ClassCounts();
  for (ObjectClass c :
       {ObjectClass::kSky, ObjectClass::kTree, ObjectClass::kBuilding, ObjectClass::kUniform}) {
    EXPECT_GT(counts[static_cast<int>(c)], 10) << ObjectClassName(c);
  }
  ObjectRecognizerOptions options;
  options.max_training_samples = 800;
  const ObjectRecognizer recognizer = ObjectRecognizer::Train(train, options);
  const RecognitionEvaluation eval = EvaluateRecognizer(recognizer, test);
  EXPECT_GT(eval.total, 500);
  EXPECT_GE(eval.accuracy, 0.95);
  for (int c = 0; c < 4; ++c) EXPECT_GE(eval.recall[c], 0.85) << c;

  const auto path = std::filesystem::temp_directory_path() / "viewseq_objects_test.svm";
  recognizer.Save(path);
  const ObjectRecognizer loaded = ObjectRecognizer::Load(path);
  EXPECT_EQ(loaded.grid(), recognizer.grid());
  EXPECT_EQ(EvaluateRecognizer(loaded, test).accuracy, eval.accuracy);
  cv::Mat image, labels;
  MakeScene(5, image, labels);
  const auto windows = loaded.RecognizeWindows(image);
  EXPECT_EQ(static_cast<int>(windows.size()), recognizer.grid().count());
  cv::Mat wrong;
  cv::resize(image, wrong, cv::Size(200, 120));
  EXPECT_THROW(loaded.RecognizeWindows(wrong), InputError);

  // A corrupt metadata file is refused with the file named.
  auto meta = path;
  meta += ".json";
  {
    std::ofstream out(meta);
    out << "{\"format\": \"viewseq-object-model\", \"grid\": {}}";
  }
  try {
    ObjectRecognizer::Load(path);
    FAIL() << "corrupt metadata accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("viewseq_objects_test.svm.json"), std::string::npos);
  }
  std::filesystem::remove(path);
  std::filesystem::remove(meta);
  EXPECT_THROW(ObjectRecognizer::Load(path), InputError);
}

TEST(WindowLabelFile, RoundTripAndErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "viewseq_window_labels_test";
  std::filesystem::create_directories(dir);
  cv::Mat image, labels;
  MakeScene(7, image, labels);
  cv::imwrite((dir / "a.png").string(), image);
  WindowLabelFile file;
  file.grid = WindowGrid(160, 120, 10);
  file.images["a.png"] = MajorityWindowLabels(labels, file.grid);
  file.Write(dir / "windows.json");
  const WindowLabelFile read = WindowLabelFile::Read(dir / "windows.json");
  EXPECT_EQ(read.images.at("a.png"), file.images.at("a.png"));
  WindowTrainingSet set;
  set.grid = file.grid;
  const int added = AddWindowLabelFile(set, dir / "windows.json");
  EXPECT_GT(added, 100);

  WindowTrainingSet other;
  other.grid = WindowGrid(160, 120, 20);
  EXPECT_THROW(AddWindowLabelFile(other, dir / "windows.json"), InputError);
  {
    std::ofstream out(dir / "bad.json");
    out << R"({"format": "viewseq-window-labels", "version": 1,
      "grid": {"image_width": 20, "image_height": 10, "window_px": 10},
      "images": [{"image": "a.png", "windows": [1, "tree", 9]}]})";
  }
  try {
    WindowLabelFile::Read(dir / "bad.json");
    FAIL() << "bad file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "images[0].windows");
  }
  std::filesystem::remove_all(dir);
}

// The fuzzer's findings in tests/fuzz/findings/window_labels and object_model: a grid of
// 100000 x 100000 pixels in windows of 1 overflowed int in count() (undefined behaviour), a
// negative width and height made a grid of positive count, and a "format" that is not a string
// let nlohmann's type_error escape ObjectRecognizer::Load. Each is an InputError naming the field.
TEST(WindowGrid, FromJsonRefusesGridsThatAreNotImages) {
  const struct {
    const char* json;
    const char* field;
  } cases[] = {
      {R"({"image_width": 100000, "image_height": 100000, "window_px": 1})", "grid"},
      {R"({"image_width": -20, "image_height": -20, "window_px": 10})", "grid.image_width"},
      {R"({"image_width": 20, "image_height": 20, "window_px": -10})", "grid.window_px"},
      {R"({"image_width": 4294967316, "image_height": 20, "window_px": 10})", "grid.image_width"},
      {R"({"image_width": 5, "image_height": 20, "window_px": 10})", "grid"},
  };
  for (const auto& c : cases) {
    try {
      WindowGrid::FromJson(nlohmann::json::parse(c.json), "g.json");
      ADD_FAILURE() << "accepted " << c.json;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
  const WindowGrid grid = WindowGrid::FromJson(
      nlohmann::json::parse(R"({"image_width": 160, "image_height": 120, "window_px": 10})"),
      "g.json");
  EXPECT_EQ(grid.count(), 192);
}

// The fuzzer's finding in tests/fuzz/findings/object_model/crash-gradient_bins-outside-int:
// a gradient_bins of 1e113 was converted to int (undefined behaviour); a count that is not a
// whole number in range is an InputError naming it now.
TEST(FeatureOptions, FromJsonRefusesABinCountThatIsNotAWholeNumber) {
  for (const double bins : {1.11111e113, -1e20, 4.5}) {
    nlohmann::json json = FeatureOptions().ToJson();
    json["gradient_bins"] = bins;
    try {
      FeatureOptions::FromJson(json, "objects.svm.json");
      ADD_FAILURE() << "accepted gradient_bins " << bins;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "features.gradient_bins") << e.what();
    }
  }
  EXPECT_EQ(FeatureOptions::FromJson(FeatureOptions().ToJson(), "x").gradient_bins,
            FeatureOptions().gradient_bins);
}

TEST(ObjectRecognizer, LoadRefusesAFormatThatIsNotAString) {
  const auto dir = std::filesystem::temp_directory_path() / "viewseq_object_format_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "objects.svm") << "svm_type c_svc\n";
  std::ofstream(dir / "objects.svm.json") << R"({"format": 1})";
  try {
    ObjectRecognizer::Load(dir / "objects.svm");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "format") << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace viewseq
