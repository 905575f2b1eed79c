#include "engine/recognition/svm_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <numeric>
#include <random>

#include <libsvm/svm.h>

#include "engine/core/error.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/io/atomic_file.h"
#include "engine/recognition/libsvm_model_text.h"

namespace viewseq {
namespace {

void Silent(const char*) {}

void SilenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function(&Silent); });
}

// libsvm reads its problem through pointers: the nodes of all rows live in one array.
struct NodeStore {
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
};

std::shared_ptr<NodeStore> MakeNodes(const std::vector<std::vector<double>>& rows,
                                     const std::vector<std::size_t>& which) {
  auto store = std::make_shared<NodeStore>();
  std::size_t total = 0;
  for (std::size_t i : which) total += rows[i].size() + 1;
  store->nodes.reserve(total);
  std::vector<std::size_t> starts;
  for (std::size_t i : which) {
    starts.push_back(store->nodes.size());
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      if (rows[i][j] != 0.0) store->nodes.push_back({static_cast<int>(j) + 1, rows[i][j]});
    }
    store->nodes.push_back({-1, 0.0});
  }
  for (std::size_t s : starts) store->rows.push_back(store->nodes.data() + s);
  return store;
}

std::vector<svm_node> RowNodes(const std::vector<double>& row) {
  std::vector<svm_node> nodes;
  nodes.reserve(row.size() + 1);
  for (std::size_t j = 0; j < row.size(); ++j) {
    if (row[j] != 0.0) nodes.push_back({static_cast<int>(j) + 1, row[j]});
  }
  nodes.push_back({-1, 0.0});
  return nodes;
}

struct Param {
  svm_parameter p{};
  std::vector<int> weight_label;
  std::vector<double> weight;
};

Param MakeParam(const SvmTrainOptions& o, double c, double gamma, bool probability,
                const std::vector<int>& labels) {
  Param param;
  svm_parameter& p = param.p;
  p.svm_type = C_SVC;
  p.kernel_type = RBF;
  p.degree = 3;
  p.gamma = gamma;
  p.coef0 = 0;
  p.cache_size = o.cache_mb;
  p.eps = o.epsilon;
  p.C = c;
  p.nu = 0.5;
  p.p = 0.1;
  p.shrinking = 1;
  p.probability = probability ? 1 : 0;
  p.nr_weight = 0;
  if (o.balance_classes) {
    std::map<int, int> counts;
    for (int l : labels) ++counts[l];
    for (const auto& [label, n] : counts) {
      param.weight_label.push_back(label);
      param.weight.push_back(static_cast<double>(labels.size()) / (counts.size() * n));
    }
    p.nr_weight = static_cast<int>(param.weight.size());
    p.weight_label = param.weight_label.data();
    p.weight = param.weight.data();
  }
  return param;
}

// Accuracy of (c, gamma) by k-fold cross-validation on `subset`; folds are stratified and
// fixed by the caller so that every grid point sees the same split.
double CrossValidate(const std::vector<std::vector<double>>& rows, const std::vector<int>& labels,
                     const std::vector<std::size_t>& subset, const std::vector<int>& fold_of,
                     int folds, const SvmTrainOptions& o, double c, double gamma) {
  std::map<int, int> correct_per_label, total_per_label;
  int correct = 0, total = 0;
  for (int k = 0; k < folds; ++k) {
    std::vector<std::size_t> train, test;
    for (std::size_t i = 0; i < subset.size(); ++i) {
      (fold_of[i] == k ? test : train).push_back(subset[i]);
    }
    if (train.empty() || test.empty()) continue;
    std::vector<int> train_labels;
    for (std::size_t i : train) train_labels.push_back(labels[i]);
    if (std::adjacent_find(train_labels.begin(), train_labels.end(), std::not_equal_to<>()) ==
        train_labels.end()) {
      continue;  // a fold with one class only cannot train a classifier
    }
    auto store = MakeNodes(rows, train);
    std::vector<double> y(train_labels.begin(), train_labels.end());
    svm_problem prob{static_cast<int>(train.size()), y.data(), store->rows.data()};
    Param param = MakeParam(o, c, gamma, false, train_labels);
    svm_model* model = svm_train(&prob, &param.p);
    for (std::size_t i : test) {
      std::vector<svm_node> x = RowNodes(rows[i]);
      const int predicted = static_cast<int>(std::lround(svm_predict(model, x.data())));
      const bool ok = predicted == labels[i];
      correct += ok;
      ++total;
      correct_per_label[labels[i]] += ok;
      ++total_per_label[labels[i]];
    }
    svm_free_and_destroy_model(&model);
  }
  if (total == 0) return 0;
  if (!o.balance_classes) return static_cast<double>(correct) / total;
  double sum = 0;
  for (const auto& [label, n] : total_per_label) sum += double(correct_per_label[label]) / n;
  return sum / total_per_label.size();
}

// Throws unless the rows, their labels and the optional group ids fit together.
void CheckTrainingData(const std::vector<std::vector<double>>& rows, const std::vector<int>& labels,
                       const std::vector<int>& groups) {
  if (rows.size() != labels.size() || rows.empty()) {
    throw ComputationError("SVM training needs as many labels as rows, and at least one row");
  }
  const std::size_t dim = rows.front().size();
  for (const auto& r : rows) {
    if (r.size() != dim) throw ComputationError("SVM training rows differ in size");
  }
  std::map<int, int> counts;
  for (int l : labels) ++counts[l];
  if (counts.size() < 2) throw ComputationError("SVM training needs at least two classes");
  if (!groups.empty() && groups.size() != rows.size()) {
    throw ComputationError("SVM training got " + std::to_string(groups.size()) + " group ids for " +
                           std::to_string(rows.size()) + " rows");
  }
}

// Group id -> fold index, the groups numbered in increasing order of their ids.
std::map<int, int> FoldOfGroup(const std::vector<int>& groups) {
  std::map<int, int> group_fold;  // group id -> fold index
  for (int g : groups) group_fold.emplace(g, 0);
  int next_fold = 0;
  for (auto& [g, fold] : group_fold) fold = next_fold++;
  return group_fold;
}

// The rows cross-validation uses (a random subset of at most max_cv_samples) and their folds.
struct CrossValidationSplit {
  std::vector<std::size_t> order;
  std::vector<int> fold_of;
  int folds = 0;
};

CrossValidationSplit SplitForCrossValidation(const std::vector<int>& labels,
                                             const SvmTrainOptions& options,
                                             const std::vector<int>& groups,
                                             std::map<int, int>& group_fold, bool by_group) {
  CrossValidationSplit split;
  Rng rng = MakeRng(options.seed, 0x5f3);
  std::vector<std::size_t>& order = split.order;
  order.resize(labels.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  if (static_cast<int>(order.size()) > options.max_cv_samples) {
    order.resize(options.max_cv_samples);
  }
  // Stratified folds: deal each class's samples round-robin; or one fold per group.
  std::map<int, int> dealt;
  std::vector<int>& fold_of = split.fold_of;
  fold_of.resize(order.size());
  const int folds = by_group ? static_cast<int>(group_fold.size()) : options.folds;
  for (std::size_t i = 0; i < order.size(); ++i) {
    fold_of[i] = by_group ? group_fold[groups[order[i]]] : dealt[labels[order[i]]]++ % folds;
  }
  split.folds = folds;
  return split;
}

// One (C, gamma) of the search grid and its cross-validated accuracy.
struct GridPoint {
  double c, gamma, acc = 0;
};

// The grid point of the highest cross-validated accuracy over log2_c x log2_gamma.
GridPoint BestByCrossValidation(const std::vector<std::vector<double>>& rows,
                                const std::vector<int>& labels, const SvmTrainOptions& options,
                                const Progress& progress, const std::vector<int>& groups,
                                std::map<int, int>& group_fold, bool by_group) {
  const CrossValidationSplit split =
      SplitForCrossValidation(labels, options, groups, group_fold, by_group);
  const std::vector<std::size_t>& order = split.order;
  const std::vector<int>& fold_of = split.fold_of;
  const int folds = split.folds;
  std::vector<GridPoint> grid;
  for (double lc : options.log2_c) {
    for (double lg : options.log2_gamma) grid.push_back({std::exp2(lc), std::exp2(lg)});
  }
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  ParallelFor(grid.size(), [&](std::size_t i) {
    progress.ThrowIfCancelled();
    grid[i].acc =
        CrossValidate(rows, labels, order, fold_of, folds, options, grid[i].c, grid[i].gamma);
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.Update(0.8 * (++done) / grid.size(), "svm cross-validation");
  });
  // Highest accuracy; ties go to the smaller C (smoother boundary), then smaller gamma.
  const GridPoint* best = &grid.front();
  for (const GridPoint& p : grid) {
    if (p.acc > best->acc + 1e-12 ||
        (std::abs(p.acc - best->acc) <= 1e-12 &&
         (p.c < best->c || (p.c == best->c && p.gamma < best->gamma)))) {
      best = &p;
    }
  }
  return *best;
}

}  // namespace

void SvmTrainOptions::Check() const {
  CheckOption(folds >= 2 && folds <= 20, "folds", "must be in [2, 20]");
  CheckOption(!cross_validate || (!log2_c.empty() && !log2_gamma.empty()), "log2_c/log2_gamma",
              "must not be empty when cross-validating");
  CheckOption(c > 0, "c", "must be positive");
  CheckFinite(gamma, "gamma");
  CheckOption(max_cv_samples >= 10, "max_cv_samples", "must be at least 10");
  CheckOption(cache_mb > 0, "cache_mb", "must be positive");
  CheckOption(epsilon > 0, "epsilon", "must be positive");
}

nlohmann::json SvmTrainOptions::ToJson() const {
  return {{"kernel", "rbf"},
          {"cross_validate", cross_validate},
          {"folds", folds},
          {"log2_c", log2_c},
          {"log2_gamma", log2_gamma},
          {"c", c},
          {"gamma", gamma},
          {"probability", probability},
          {"max_cv_samples", max_cv_samples},
          {"balance_classes", balance_classes},
          {"seed", seed}};
}

void SvmClassifier::ModelDeleter::operator()(svm_model* model) const {
  svm_free_and_destroy_model(&model);
}

SvmClassifier::SvmClassifier() = default;
SvmClassifier::~SvmClassifier() = default;
SvmClassifier::SvmClassifier(SvmClassifier&&) noexcept = default;
SvmClassifier& SvmClassifier::operator=(SvmClassifier&&) noexcept = default;

void SvmClassifier::CacheLabels() {
  labels_.assign(svm_get_nr_class(model_.get()), 0);
  svm_get_labels(model_.get(), labels_.data());
}

SvmClassifier SvmClassifier::Train(const std::vector<std::vector<double>>& rows,
                                   const std::vector<int>& labels, const SvmTrainOptions& options,
                                   const Progress& progress, const std::vector<int>& groups) {
  options.Check();
  SilenceLibsvm();
  CheckTrainingData(rows, labels, groups);
  const std::size_t dim = rows.front().size();
  std::map<int, int> group_fold = FoldOfGroup(groups);
  const bool by_group = group_fold.size() >= 2;

  SvmClassifier result;
  result.dimension_ = static_cast<int>(dim);
  const double default_gamma = 1.0 / std::max<std::size_t>(dim, 1);
  double best_c = options.c;
  double best_gamma = options.gamma > 0 ? options.gamma : default_gamma;
  double best_acc = 0;
  if (options.cross_validate) {
    const GridPoint best =
        BestByCrossValidation(rows, labels, options, progress, groups, group_fold, by_group);
    best_c = best.c;
    best_gamma = best.gamma;
    best_acc = best.acc;
  }
  progress.Update(0.85, "svm training");
  std::vector<std::size_t> all(rows.size());
  std::iota(all.begin(), all.end(), 0);
  auto store = MakeNodes(rows, all);
  std::vector<double> y(labels.begin(), labels.end());
  svm_problem prob{static_cast<int>(rows.size()), y.data(), store->rows.data()};
  Param param = MakeParam(options, best_c, best_gamma, options.probability, labels);
  if (const char* err = svm_check_parameter(&prob, &param.p)) {
    throw ComputationError(std::string("libsvm refused the parameters: ") + err);
  }
  // libsvm's probability fit draws folds with rand(): seed it for reproducible models.
  std::srand(static_cast<unsigned>(options.seed));
  result.model_.reset(svm_train(&prob, &param.p));
  if (!result.model_) throw ComputationError("libsvm training failed");
  result.training_nodes_ = store;
  result.selection_ = {best_c, best_gamma, best_acc, by_group && options.cross_validate};
  result.CacheLabels();
  progress.Update(1.0, "svm training");
  return result;
}

bool SvmClassifier::HasProbability() const {
  return model_ && svm_check_probability_model(model_.get()) != 0;
}

int SvmClassifier::Predict(const std::vector<double>& row) const {
  if (!model_) throw ComputationError("SVM is not trained");
  std::vector<svm_node> x = RowNodes(row);
  return static_cast<int>(std::lround(svm_predict(model_.get(), x.data())));
}

std::vector<double> SvmClassifier::Probabilities(const std::vector<double>& row) const {
  if (!HasProbability()) throw ComputationError("SVM has no probability model");
  std::vector<svm_node> x = RowNodes(row);
  std::vector<double> p(labels_.size(), 0.0);
  svm_predict_probability(model_.get(), x.data(), p.data());
  return p;
}

double SvmClassifier::ProbabilityOf(const std::vector<double>& row, int label) const {
  const std::vector<double> p = Probabilities(row);
  for (std::size_t i = 0; i < labels_.size(); ++i) {
    if (labels_[i] == label) return p[i];
  }
  return 0.0;
}

double SvmClassifier::DecisionValue(const std::vector<double>& row, int positive_label) const {
  if (!model_) throw ComputationError("SVM is not trained");
  if (labels_.size() != 2) throw ComputationError("decision values need a binary SVM");
  std::vector<svm_node> x = RowNodes(row);
  double value = 0;
  svm_predict_values(model_.get(), x.data(), &value);
  return labels_[0] == positive_label ? value : -value;
}

void SvmClassifier::Save(const std::filesystem::path& path) const {
  if (!model_) throw ComputationError("cannot save an untrained SVM");
  WriteAtomicallyWith(path, [&](const std::filesystem::path& tmp) {
    if (svm_save_model(tmp.c_str(), model_.get()) != 0) {
      throw IoError("could not write the SVM model " + path.string());
    }
  });
}

SvmClassifier SvmClassifier::Load(const std::filesystem::path& path, int dimension) {
  SilenceLibsvm();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "SVM model file is missing or unreadable");
  std::string first;
  in >> first;
  if (first != "svm_type") {
    throw InputError(path.string(), 1, "svm_type", "not a libsvm model file");
  }
  in.seekg(0);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // libsvm's reader trusts the file: a truncated model crashes it.
  InspectLibsvmModel(text, path.string());
  SvmClassifier result;
  result.model_.reset(svm_load_model(path.c_str()));
  if (!result.model_) {
    throw InputError(path.string(), 0, "", "corrupt libsvm model (libsvm could not parse it)");
  }
  const svm_model* m = result.model_.get();
  if (m->nr_class < 2 || m->l <= 0) {
    throw InputError(path.string(), 0, "nr_class", "model needs at least two classes");
  }
  int max_index = 0;
  for (int i = 0; i < m->l; ++i) {
    for (const svm_node* n = m->SV[i]; n->index != -1; ++n)
      max_index = std::max(max_index, n->index);
  }
  if (dimension > 0 && max_index > dimension) {
    throw InputError(path.string(), 0, "SV",
                     "support vectors use feature " + std::to_string(max_index) +
                         " but the model's metadata says " + std::to_string(dimension) +
                         " features");
  }
  result.dimension_ = dimension > 0 ? dimension : max_index;
  result.selection_ = {0, m->param.gamma, 0};  // C is not stored in the file
  result.CacheLabels();
  return result;
}

}  // namespace viewseq
