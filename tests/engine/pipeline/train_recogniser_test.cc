// The labelling tool's training job: labelled windows read from window-label files on disk, a
// real object SVM trained on a stratified split, per-class figures on the held-out windows,
// the model saved and read back; the settings come from the tree.
#include "engine/pipeline/train_recogniser.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/recognition/training_set.h"
#include "tests/labelled_photographs.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path TempFolder(const std::string& name) {
  return fs::temp_directory_path() /
         ("viewseq_train_recogniser_" + name + "_" + std::to_string(::getpid()));
}

TEST(TrainRecogniser, ReportsPerClassAccuracyAndSavesTheModel) {
  const fs::path folder = TempFolder("report");
  const fs::path labels = test::WriteLabelledPhotographs(folder);
  PipelineSettings tree;
  tree.recognizer.svm.cross_validate = false;
  const RecogniserTrainingOptions options =
      RecogniserTrainingOptionsFor(tree, folder / "object_model.svm");
  EXPECT_FALSE(options.recognizer.svm.cross_validate);
  ObjectRecognizer trained;
  std::vector<std::string> stages;
  const Progress progress([&](double, const std::string& stage) { stages.push_back(stage); },
                          CancellationToken());
  const RecogniserTrainingReport report =
      TrainRecogniserFromLabelFiles({labels}, options, progress, &trained);
  EXPECT_EQ(report.images, 2);
  // 2 images x 24 windows; a quarter of each class held out.
  EXPECT_EQ(report.training_windows + report.evaluation_windows, 48);
  EXPECT_EQ(report.evaluation_windows, 12);
  EXPECT_GE(report.overall_accuracy, 0.99);
  ASSERT_EQ(report.classes.size(), 5u);
  int classes_held_out = 0;
  for (const auto& c : report.classes) {
    if (c.windows == 0) continue;
    ++classes_held_out;
    EXPECT_EQ(c.correct, c.windows) << ObjectClassName(c.object_class);
  }
  EXPECT_EQ(classes_held_out, 3);
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.front(), "reading labelled windows");
  EXPECT_EQ(stages.back(), "done");
  // The saved model reads back and names the first photograph's windows as the labels do.
  EXPECT_EQ(report.model_path, folder / "object_model.svm");
  const ObjectRecognizer loaded = ObjectRecognizer::Load(folder / "object_model.svm");
  const cv::Mat image = cv::imread((folder / "img0.png").string());
  const std::vector<WindowRecognition> windows = loaded.RecognizeWindows(image);
  const std::vector<WindowRecognition> in_memory = trained.RecognizeWindows(image);
  ASSERT_EQ(windows.size(), 24u);
  const WindowLabelFile file = WindowLabelFile::Read(labels);
  const std::vector<ObjectClass>& truth = file.images.at("img0.png");
  for (std::size_t w = 0; w < windows.size(); ++w) {
    EXPECT_EQ(windows[w].label, truth[w]) << w;
    EXPECT_EQ(in_memory[w].label, windows[w].label) << w;
  }
  EXPECT_NE(FormatTrainingReport(report).find("tree: 6, 6, 100.0 %"), std::string::npos)
      << FormatTrainingReport(report);
  fs::remove_all(folder);
}

TEST(TrainRecogniser, RefusesOneClassNoFileAndBadOptionsAndWritesNothing) {
  const fs::path folder = TempFolder("refuse");
  const fs::path labels = test::WriteLabelledPhotographs(folder);
  WindowLabelFile one = WindowLabelFile::Read(labels);
  for (auto& [name, classes] : one.images) classes.assign(classes.size(), ObjectClass::kTree);
  one.Write(folder / "one.json");
  RecogniserTrainingOptions options;
  options.recognizer.svm.cross_validate = false;
  options.model_path = folder / "object_model.svm";
  EXPECT_THROW(TrainRecogniserFromLabelFiles({folder / "one.json"}, options, Progress()),
               ComputationError);
  EXPECT_THROW(TrainRecogniserFromLabelFiles({}, options, Progress()), InputError);
  options.evaluation_fraction = 1.0;
  EXPECT_THROW(TrainRecogniserFromLabelFiles({labels}, options, Progress()), OptionsError);
  CancellationToken token;
  token.Cancel();
  options.evaluation_fraction = 0.25;
  EXPECT_THROW(TrainRecogniserFromLabelFiles({labels}, options, Progress({}, token)),
               CancelledError);
  EXPECT_FALSE(fs::exists(options.model_path));
  fs::remove_all(folder);
}

}  // namespace
}  // namespace viewseq
