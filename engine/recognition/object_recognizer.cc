#include "engine/recognition/object_recognizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/rng.h"
#include "engine/io/atomic_file.h"
#include "engine/recognition/file_util.h"

namespace viewseq {

void ObjectRecognizerOptions::Check() const {
  svm.Check();
  CheckOption(max_training_samples >= 10, "max_training_samples", "must be at least 10");
}

nlohmann::json ObjectRecognizerOptions::ToJson() const {
  return {{"svm", svm.ToJson()},
          {"max_training_samples", max_training_samples},
          {"group_folds", group_folds}};
}

ObjectRecognizer ObjectRecognizer::Train(const WindowTrainingSet& set,
                                         const ObjectRecognizerOptions& options,
                                         const Progress& progress) {
  options.Check();
  set.grid.Check();
  set.features.Check();
  // Class-balanced subset: small classes are kept whole, large ones share the rest of the
  // budget, so that "other" and "tree" are not drowned by sky and road.
  std::map<int, std::vector<std::size_t>> by_class;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    const int id = static_cast<int>(set.samples[i].label);
    if (id >= 1 && id <= kObjectClassCount) by_class[id].push_back(i);
  }
  if (by_class.size() < 2) {
    throw ComputationError("the object recogniser needs windows of at least two classes, got " +
                           std::to_string(by_class.size()));
  }
  Rng rng = MakeRng(options.svm.seed, 0x0b1);
  std::vector<std::pair<int, std::vector<std::size_t>*>> classes;
  for (auto& [id, list] : by_class) {
    std::shuffle(list.begin(), list.end(), rng);
    classes.push_back({id, &list});
  }
  std::sort(classes.begin(), classes.end(),
            [](const auto& a, const auto& b) { return a.second->size() < b.second->size(); });
  std::size_t budget = options.max_training_samples;
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const std::size_t share = budget / (classes.size() - k);
    const std::size_t take = std::min(share, classes[k].second->size());
    chosen.insert(chosen.end(), classes[k].second->begin(), classes[k].second->begin() + take);
    budget -= take;
  }
  std::vector<std::vector<double>> raw;
  std::vector<int> labels, groups;
  for (std::size_t i : chosen) {
    raw.push_back(set.samples[i].features);
    labels.push_back(static_cast<int>(set.samples[i].label));
    groups.push_back(set.samples[i].group);
  }
  if (!options.group_folds) groups.clear();
  ObjectRecognizer r;
  r.grid_ = set.grid;
  r.features_ = set.features;
  r.scaling_ = FeatureScaling::Fit(raw);
  std::vector<std::vector<double>> scaled;
  scaled.reserve(raw.size());
  for (const auto& row : raw) scaled.push_back(r.scaling_.Apply(row));
  SvmTrainOptions svm_options = options.svm;
  svm_options.probability = true;
  r.svm_ = SvmClassifier::Train(scaled, labels, svm_options, progress, groups);
  return r;
}

WindowRecognition ObjectRecognizer::RecognizeFeatures(const std::vector<double>& features) const {
  if (!IsTrained()) throw ComputationError("object recogniser is not trained");
  const std::vector<double> x = scaling_.Apply(features);
  WindowRecognition out;
  if (svm_.HasProbability()) {
    const std::vector<double> p = svm_.Probabilities(x);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int index = ObjectClassIndex(static_cast<ObjectClass>(svm_.labels()[i]));
      if (index >= 0 && index < kObjectClassCount) out.probabilities[index] = p[i];
    }
    int best = 0;
    for (int i = 1; i < kObjectClassCount; ++i) {
      if (out.probabilities[i] > out.probabilities[best]) best = i;
    }
    out.label = kObjectClasses[best];
  } else {
    out.label = static_cast<ObjectClass>(svm_.Predict(x));
    const int index = ObjectClassIndex(out.label);
    if (index >= 0) out.probabilities[index] = 1.0;
  }
  return out;
}

std::vector<WindowRecognition> ObjectRecognizer::RecognizeWindows(const cv::Mat& image_bgr) const {
  if (!IsTrained()) throw ComputationError("object recogniser is not trained");
  if (!grid_.Fits(image_bgr.size())) {
    throw InputError("image of " + std::to_string(image_bgr.cols) + "x" +
                     std::to_string(image_bgr.rows) +
                     " does not match the object model's window grid " + grid_.ToString());
  }
  const auto features = ComputeWindowFeatures(image_bgr, grid_, features_);
  std::vector<WindowRecognition> out;
  out.reserve(features.size());
  for (const auto& f : features) out.push_back(RecognizeFeatures(f));
  return out;
}

nlohmann::json ObjectRecognizer::MetadataJson() const {
  nlohmann::json classes = nlohmann::json::array();
  for (int label : svm_.labels()) {
    classes.push_back(std::string(ObjectClassName(static_cast<ObjectClass>(label))));
  }
  return {{"format", "viewseq-object-model"},
          {"version", 1},
          {"grid", grid_.ToJson()},
          {"features", features_.ToJson()},
          {"dimension", features_.Dimension()},
          {"scaling", scaling_.ToJson()},
          {"svm",
           {{"kernel", "rbf"},
            {"c", svm_.selection().c},
            {"gamma", svm_.selection().gamma},
            {"cv_accuracy", svm_.selection().cv_accuracy},
            {"cv_folds", svm_.selection().group_folds ? "one per group" : "stratified"},
            {"labels", svm_.labels()},
            {"classes", classes}}}};
}

void ObjectRecognizer::Save(const std::filesystem::path& model_path) const {
  if (!IsTrained()) throw ComputationError("cannot save an untrained object recogniser");
  svm_.Save(model_path);
  std::filesystem::path meta = model_path;
  meta += ".json";
  WriteFileAtomically(meta, MetadataJson().dump(2) + "\n");
}

ObjectRecognizer ObjectRecognizer::Load(const std::filesystem::path& model_path) {
  std::filesystem::path meta_path = model_path;
  meta_path += ".json";
  const nlohmann::json meta = recognition_internal::ReadJson(meta_path);
  const std::string file = meta_path.string();
  // Compared as JSON: value("format", "") threw nlohmann's type_error for a format that is
  // not a string.
  if (!meta.is_object() || !meta.contains("format") || meta["format"] != "viewseq-object-model") {
    throw InputError(file, 0, "format", "must be \"viewseq-object-model\"");
  }
  ObjectRecognizer r;
  if (!meta.contains("grid")) throw InputError(file, 0, "grid", "missing");
  r.grid_ = WindowGrid::FromJson(meta["grid"], file);
  if (!meta.contains("features")) throw InputError(file, 0, "features", "missing");
  r.features_ = FeatureOptions::FromJson(meta["features"], file);
  if (!meta.contains("scaling")) throw InputError(file, 0, "scaling", "missing");
  r.scaling_ = FeatureScaling::FromJson(meta["scaling"], file);
  if (r.scaling_.Dimension() != r.features_.Dimension()) {
    throw InputError(file, 0, "scaling",
                     "has " + std::to_string(r.scaling_.Dimension()) + " ranges for " +
                         std::to_string(r.features_.Dimension()) + " features");
  }
  r.svm_ = SvmClassifier::Load(model_path, r.features_.Dimension());
  for (int label : r.svm_.labels()) {
    if (label < 1 || label > kObjectClassCount) {
      throw InputError(model_path.string(), 0, "label",
                       "class id " + std::to_string(label) + " is not an object class");
    }
  }
  return r;
}

nlohmann::json RecognitionEvaluation::ToJson() const {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json per_class = nlohmann::json::object();
  for (int i = 0; i < kObjectClassCount; ++i) {
    per_class[std::string(ObjectClassName(kObjectClasses[i]))] = {
        {"precision", num(precision[i])}, {"recall", num(recall[i])}, {"support", support[i]}};
  }
  nlohmann::json names = nlohmann::json::array();
  for (ObjectClass c : kObjectClasses) names.push_back(std::string(ObjectClassName(c)));
  return {{"accuracy", accuracy},
          {"windows", total},
          {"per_class", per_class},
          {"confusion_classes", names},
          {"confusion", confusion}};
}

RecognitionEvaluation EvaluateRecognizer(const ObjectRecognizer& recognizer,
                                         const WindowTrainingSet& test) {
  if (!(test.grid == recognizer.grid()) || !(test.features == recognizer.features())) {
    throw InputError("held-out windows use grid " + test.grid.ToString() +
                     " but the object model uses " + recognizer.grid().ToString() +
                     " (or different features)");
  }
  RecognitionEvaluation e;
  int correct = 0;
  for (const WindowSample& s : test.samples) {
    const int t = ObjectClassIndex(s.label);
    if (t < 0) continue;
    const int p = ObjectClassIndex(recognizer.RecognizeFeatures(s.features).label);
    if (p < 0) continue;
    ++e.confusion[t][p];
    ++e.total;
    correct += t == p;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int c = 0; c < kObjectClassCount; ++c) {
    int row = 0, col = 0;
    for (int k = 0; k < kObjectClassCount; ++k) {
      row += e.confusion[c][k];
      col += e.confusion[k][c];
    }
    e.support[c] = row;
    e.recall[c] = row > 0 ? double(e.confusion[c][c]) / row : nan;
    e.precision[c] = col > 0 ? double(e.confusion[c][c]) / col : nan;
  }
  e.accuracy = e.total > 0 ? double(correct) / e.total : 0;
  return e;
}

}  // namespace viewseq
