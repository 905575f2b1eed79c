#include "engine/pipeline/train_recogniser.h"

#include <algorithm>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/rng.h"
#include "engine/recognition/training_set.h"

namespace viewseq {
namespace {

// Every labelled window of the files, on the grid of the first; counts their images.
WindowTrainingSet ReadLabelledWindows(const std::vector<std::filesystem::path>& label_files,
                                      const FeatureOptions& features, const Progress& progress,
                                      int* images) {
  WindowTrainingSet all;
  all.grid = WindowLabelFile::Read(label_files.front()).grid;
  all.features = features;
  for (std::size_t i = 0; i < label_files.size(); ++i) {
    *images += static_cast<int>(WindowLabelFile::Read(label_files[i]).images.size());
    AddWindowLabelFile(all, label_files[i]);
    progress.Update(0.2 * static_cast<double>(i + 1) / label_files.size(),
                    "reading labelled windows");
  }
  return all;
}

// Stratified split: every class keeps `evaluation_fraction` of its windows for the report (at
// least one when it has two or more), shuffled with `seed`.
void SplitByClass(const WindowTrainingSet& all, double evaluation_fraction, std::uint64_t seed,
                  WindowTrainingSet* train, WindowTrainingSet* test) {
  *train = {all.grid, all.features, {}};
  *test = {all.grid, all.features, {}};
  Rng rng = MakeRng(seed, 0x1abe1);
  for (ObjectClass c : kObjectClasses) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < all.samples.size(); ++i) {
      if (all.samples[i].label == c) members.push_back(i);
    }
    std::shuffle(members.begin(), members.end(), rng);
    std::size_t held = static_cast<std::size_t>(evaluation_fraction * members.size());
    if (held == 0 && members.size() >= 2) held = 1;
    for (std::size_t j = 0; j < members.size(); ++j) {
      (j < held ? test : train)->samples.push_back(all.samples[members[j]]);
    }
  }
}

// The held-out figures of `recognizer` on `test`, overall and per class.
void ReportHeldOut(const ObjectRecognizer& recognizer, const WindowTrainingSet& test,
                   RecogniserTrainingReport* report) {
  if (test.samples.empty()) return;
  const RecognitionEvaluation evaluation = EvaluateRecognizer(recognizer, test);
  report->overall_accuracy = evaluation.accuracy;
  for (int k = 0; k < kObjectClassCount; ++k) {
    RecogniserTrainingReport::ClassFigures figures;
    figures.object_class = kObjectClasses[k];
    figures.windows = evaluation.support[k];
    figures.correct = evaluation.confusion[k][k];
    figures.accuracy =
        figures.windows > 0 ? static_cast<double>(figures.correct) / figures.windows : 0.0;
    report->classes.push_back(figures);
  }
}

}  // namespace

std::string FormatTrainingReport(const RecogniserTrainingReport& report) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << "object recogniser trained from " << report.images << " labelled image(s)\n";
  out << "windows: " << report.training_windows << " for training, " << report.evaluation_windows
      << " held out\n";
  out << "overall accuracy on held-out windows: " << 100.0 * report.overall_accuracy << " %\n";
  out << "per class (held-out windows, correct, accuracy):\n";
  for (const auto& c : report.classes) {
    out << "  " << ObjectClassName(c.object_class) << ": " << c.windows << ", " << c.correct
        << ", ";
    if (c.windows > 0) {
      out << 100.0 * c.accuracy << " %\n";
    } else {
      out << "-\n";
    }
  }
  if (!report.model_path.empty()) out << "model: " << report.model_path.string() << "\n";
  return out.str();
}

void RecogniserTrainingOptions::Check() const {
  recognizer.Check();
  features.Check();
  CheckOption(evaluation_fraction > 0 && evaluation_fraction < 1, "evaluation_fraction",
              "must lie in (0, 1)");
}

RecogniserTrainingOptions RecogniserTrainingOptionsFor(const PipelineSettings& settings,
                                                       const std::filesystem::path& model_path) {
  RecogniserTrainingOptions options;
  options.recognizer = settings.recognizer;
  options.features = settings.features;
  options.seed = settings.experiment.seed;
  options.model_path = model_path;
  return options;
}

RecogniserTrainingReport TrainRecogniserFromLabelFiles(
    const std::vector<std::filesystem::path>& label_files, const RecogniserTrainingOptions& options,
    const Progress& progress, ObjectRecognizer* trained) {
  options.Check();
  if (label_files.empty()) throw InputError("no window-label file given");
  progress.Update(0.0, "reading labelled windows");
  RecogniserTrainingReport report;
  const WindowTrainingSet all =
      ReadLabelledWindows(label_files, options.features, progress, &report.images);
  WindowTrainingSet train, test;
  SplitByClass(all, options.evaluation_fraction, options.seed, &train, &test);
  report.training_windows = static_cast<int>(train.samples.size());
  report.evaluation_windows = static_cast<int>(test.samples.size());
  ObjectRecognizer recognizer =
      ObjectRecognizer::Train(train, options.recognizer, progress.Sub(0.2, 0.9));
  progress.Update(0.9, "evaluating");
  ReportHeldOut(recognizer, test, &report);
  if (!options.model_path.empty()) {
    recognizer.Save(options.model_path);
    report.model_path = options.model_path;
  }
  progress.Update(1.0, "done");
  if (trained) *trained = std::move(recognizer);
  return report;
}

}  // namespace viewseq
