#include "engine/localization/location_models.h"

#include <cmath>
#include <cstdio>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"
#include "engine/recognition/file_util.h"

namespace viewseq {
namespace {

constexpr int kPositive = 1;
constexpr int kNegative = -1;

std::string ModelFileName(int location) {
  char name[32];
  std::snprintf(name, sizeof(name), "location_%02d.model", location);
  return name;
}

}  // namespace

const char* LocationEncodingName(LocationEncoding encoding) {
  return encoding == LocationEncoding::kOneHot ? "onehot" : "probabilities";
}

LocationEncoding LocationEncodingFromName(const std::string& name) {
  if (name == "onehot") return LocationEncoding::kOneHot;
  if (name == "probabilities") return LocationEncoding::kProbabilities;
  throw InputError("unknown location encoding '" + name + "' (onehot, probabilities)");
}

std::vector<double> EncodeView(const std::vector<WindowRecognition>& windows,
                               LocationEncoding encoding) {
  std::vector<double> out(windows.size() * kObjectClassCount, 0.0);
  for (std::size_t w = 0; w < windows.size(); ++w) {
    double* cell = out.data() + w * kObjectClassCount;
    if (encoding == LocationEncoding::kOneHot) {
      const int index = ObjectClassIndex(windows[w].label);
      if (index >= 0) cell[index] = 1.0;
    } else {
      for (int c = 0; c < kObjectClassCount; ++c) cell[c] = windows[w].probabilities[c];
    }
  }
  return out;
}

void LocationModelsOptions::Check() const {
  svm.Check();
  CheckOption(decision_scale > 0, "decision_scale", "must be positive");
  CheckOption(likelihood == LikelihoodSource::kDecision || svm.probability, "svm.probability",
              "must be on when likelihoods come from probabilities");
}

nlohmann::json LocationModelsOptions::ToJson() const {
  return {{"encoding", LocationEncodingName(encoding)},
          {"likelihood", likelihood == LikelihoodSource::kProbability ? "probability" : "decision"},
          {"decision_scale", decision_scale},
          {"svm", svm.ToJson()}};
}

LocationModels LocationModels::Train(const std::vector<std::vector<std::vector<double>>>& views,
                                     const WindowGrid& grid, const LocationModelsOptions& options,
                                     const Progress& progress) {
  options.Check();
  if (views.size() < 2) {
    throw InputError("location models need at least two locations, got " +
                     std::to_string(views.size()));
  }
  int dimension = -1;
  for (std::size_t l = 0; l < views.size(); ++l) {
    if (views[l].empty()) {
      throw InputError("location " + std::to_string(l) + " has no training views");
    }
    for (const auto& v : views[l]) {
      if (dimension < 0) dimension = static_cast<int>(v.size());
      if (static_cast<int>(v.size()) != dimension || dimension == 0) {
        throw ComputationError("location " + std::to_string(l) +
                               " has a view vector of a different size (" +
                               std::to_string(v.size()) + " vs " + std::to_string(dimension) +
                               "): the views were cut with different window grids");
      }
    }
  }
  LocationModels m;
  m.grid_ = grid;
  m.options_ = options;
  m.dimension_ = dimension;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> owner;
  for (std::size_t l = 0; l < views.size(); ++l) {
    for (const auto& v : views[l]) {
      rows.push_back(v);
      owner.push_back(l);
    }
  }
  for (std::size_t l = 0; l < views.size(); ++l) {
    progress.Update(static_cast<double>(l) / views.size(), "location SVMs");
    std::vector<int> labels(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      labels[i] = owner[i] == l ? kPositive : kNegative;
    }
    SvmTrainOptions svm = options.svm;
    svm.seed = options.svm.seed + l;
    m.svms_.push_back(SvmClassifier::Train(rows, labels, svm));
  }
  progress.Update(1.0, "location SVMs");
  return m;
}

std::vector<double> LocationModels::Likelihoods(const std::vector<double>& encoded_view) const {
  if (static_cast<int>(encoded_view.size()) != dimension_) {
    throw InputError("view vector has " + std::to_string(encoded_view.size()) +
                     " values, the location models expect " + std::to_string(dimension_) +
                     " (window grid " + grid_.ToString() + ")");
  }
  std::vector<double> out(svms_.size());
  for (std::size_t l = 0; l < svms_.size(); ++l) {
    if (options_.likelihood == LikelihoodSource::kProbability && svms_[l].HasProbability()) {
      out[l] = svms_[l].ProbabilityOf(encoded_view, kPositive);
    } else {
      const double f = svms_[l].DecisionValue(encoded_view, kPositive);
      out[l] = 1.0 / (1.0 + std::exp(-options_.decision_scale * f));
    }
  }
  return out;
}

nlohmann::json LocationModels::MetadataJson() const {
  nlohmann::json files = nlohmann::json::array();
  for (int l = 0; l < LocationCount(); ++l) files.push_back(ModelFileName(l));
  return {{"format", "viewseq-location-models"},
          {"version", 1},
          {"locations", LocationCount()},
          {"dimension", dimension_},
          {"classes_per_window", kObjectClassCount},
          {"positive_label", kPositive},
          {"grid", grid_.ToJson()},
          {"options", options_.ToJson()},
          {"models", files}};
}

void LocationModels::Save(const std::filesystem::path& dir) const {
  if (svms_.empty()) throw ComputationError("cannot save empty location models");
  std::filesystem::create_directories(dir);
  for (int l = 0; l < LocationCount(); ++l) svms_[l].Save(dir / ModelFileName(l));
  WriteFileAtomically(dir / "locations.json", MetadataJson().dump(2) + "\n");
}

LocationModels LocationModels::Load(const std::filesystem::path& dir) {
  const std::filesystem::path meta_path = dir / "locations.json";
  const nlohmann::json meta = recognition_internal::ReadJson(meta_path);
  const std::string file = meta_path.string();
  // Every member through JsonView, so that one of the wrong type is an InputError naming it
  // (nlohmann's value() threw its own type_error past the reader).
  const JsonView view(meta, file);
  if (!meta.is_object() || !meta.contains("format") ||
      meta["format"] != "viewseq-location-models") {
    throw InputError(file, 0, "format", "must be \"viewseq-location-models\"");
  }
  LocationModels m;
  const int count = view.Int("locations");
  if (count < 2) throw InputError(file, 0, "locations", "must be at least 2");
  m.dimension_ = view.Int("dimension");
  if (!meta.contains("grid")) throw InputError(file, 0, "grid", "missing");
  m.grid_ = WindowGrid::FromJson(meta["grid"], file);
  if (m.dimension_ != m.grid_.count() * kObjectClassCount) {
    throw InputError(file, 0, "dimension",
                     std::to_string(m.dimension_) + " does not match the grid " +
                         m.grid_.ToString() + " x " + std::to_string(kObjectClassCount) +
                         " classes");
  }
  const nlohmann::json no_options = nlohmann::json::object();
  const JsonView opts = view.Has("options") ? view.Object("options") : JsonView(no_options, file);
  const std::string encoding = opts.StringOr("encoding", "onehot");
  if (encoding != "onehot" && encoding != "probabilities") {
    opts.Fail("encoding", "unknown location encoding '" + encoding + "' (onehot, probabilities)");
  }
  m.options_.encoding = LocationEncodingFromName(encoding);
  m.options_.likelihood = opts.StringOr("likelihood", "probability") == "decision"
                              ? LikelihoodSource::kDecision
                              : LikelihoodSource::kProbability;
  m.options_.decision_scale = opts.DoubleOr("decision_scale", 2.0);
  for (int l = 0; l < count; ++l) {
    SvmClassifier svm = SvmClassifier::Load(dir / ModelFileName(l), m.dimension_);
    if (svm.labels().size() != 2) {
      throw InputError((dir / ModelFileName(l)).string(), 0, "nr_class",
                       "a location model must be binary");
    }
    m.svms_.push_back(std::move(svm));
  }
  return m;
}

}  // namespace viewseq
