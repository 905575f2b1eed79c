#include "engine/recognition/svm_classifier.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"

namespace viewseq {
namespace {

// Three well-separated Gaussian blobs in 4-D.
void MakeBlobs(int per_class, std::uint64_t seed, std::vector<std::vector<double>>& rows,
               std::vector<int>& labels) {
  Rng rng = MakeRng(seed);
  std::normal_distribution<double> noise(0.0, 0.15);
  const double centres[3][4] = {{-0.6, -0.6, 0, 0.5}, {0.6, -0.6, 0.3, -0.5}, {0, 0.7, -0.4, 0}};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < per_class; ++i) {
      std::vector<double> r(4);
      for (int d = 0; d < 4; ++d) r[d] = centres[c][d] + noise(rng);
      rows.push_back(r);
      labels.push_back(c + 1);
    }
  }
}

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("viewseq_svm_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(SvmClassifier, SeparatesBlobsWithCrossValidatedParameters) {
  std::vector<std::vector<double>> train, test;
  std::vector<int> train_labels, test_labels;
  MakeBlobs(60, 1, train, train_labels);
  MakeBlobs(100, 2, test, test_labels);
  SvmTrainOptions options;
  const SvmClassifier svm = SvmClassifier::Train(train, train_labels, options);
  EXPECT_GE(svm.selection().cv_accuracy, 0.97);
  EXPECT_GT(svm.selection().c, 0);
  int correct = 0;
  for (std::size_t i = 0; i < test.size(); ++i) {
    correct += svm.Predict(test[i]) == test_labels[i];
    const std::vector<double> p = svm.Probabilities(test[i]);
    double sum = 0;
    for (double v : p) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-6);
  }
  EXPECT_GE(static_cast<double>(correct) / test.size(), 0.98);
  EXPECT_GT(svm.ProbabilityOf(test[0], test_labels[0]), 0.5);
}

// Two groups whose classes sit on opposite sides: random folds see both groups and find the
// pattern, folds by group must predict one group from the other and fail. The choice of folds
// is what the cross-validated accuracy reports.
TEST(SvmClassifier, GroupFoldsHoldOutWholeGroups) {
  Rng rng = MakeRng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<std::vector<double>> rows;
  std::vector<int> labels, groups;
  for (int g = 0; g < 2; ++g) {
    for (int c = 0; c < 2; ++c) {
      for (int i = 0; i < 40; ++i) {
        const double side = (c == g) ? -0.7 : 0.7;  // group 1 swaps the sides
        rows.push_back({side + noise(rng), (g == 0 ? -0.7 : 0.7) + noise(rng)});
        labels.push_back(c + 1);
        groups.push_back(g);
      }
    }
  }
  SvmTrainOptions o;
  o.probability = false;
  const SvmClassifier stratified = SvmClassifier::Train(rows, labels, o);
  EXPECT_FALSE(stratified.selection().group_folds);
  EXPECT_GT(stratified.selection().cv_accuracy, 0.9);
  const SvmClassifier grouped = SvmClassifier::Train(rows, labels, o, Progress(), groups);
  EXPECT_TRUE(grouped.selection().group_folds);
  EXPECT_LT(grouped.selection().cv_accuracy, 0.6);
  // The final model is trained on everything either way.
  int correct = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) correct += grouped.Predict(rows[i]) == labels[i];
  EXPECT_GT(correct, 0.9 * rows.size());
  // One group only: ordinary stratified folds; a wrong number of group ids is an error.
  const SvmClassifier one =
      SvmClassifier::Train(rows, labels, o, Progress(), std::vector<int>(rows.size(), 3));
  EXPECT_FALSE(one.selection().group_folds);
  EXPECT_THROW(SvmClassifier::Train(rows, labels, o, Progress(), {0, 1}), ComputationError);
}

// A model of three blobs with fixed parameters (no cross-validation), and its training rows.
SvmClassifier BlobModel(std::vector<std::vector<double>>* rows) {
  std::vector<int> labels;
  MakeBlobs(30, 3, *rows, labels);
  SvmTrainOptions options;
  options.cross_validate = false;
  return SvmClassifier::Train(*rows, labels, options);
}

TEST(SvmClassifier, SaveLoadPredictsTheSame) {
  std::vector<std::vector<double>> rows;
  const SvmClassifier svm = BlobModel(&rows);
  const auto path = TempPath("model.svm");
  svm.Save(path);
  const SvmClassifier loaded = SvmClassifier::Load(path, 4);
  EXPECT_EQ(loaded.labels(), svm.labels());
  for (const auto& r : rows) {
    EXPECT_EQ(loaded.Predict(r), svm.Predict(r));
    EXPECT_NEAR(loaded.Probabilities(r)[0], svm.Probabilities(r)[0], 1e-5);
  }
  std::filesystem::remove(path);
}

// libsvm's own reader crashed on a model cut short (the fuzzer's finding in
// tests/fuzz/findings/object_model); every cut of a real model is refused with the file named.
TEST(SvmClassifier, ATruncatedModelIsRefusedBeforeLibsvmReadsIt) {
  std::vector<std::vector<double>> rows;
  const auto path = TempPath("whole.svm");
  BlobModel(&rows).Save(path);
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 200u);
  const auto cut = TempPath("cut.svm");
  for (const double fraction : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    {
      std::ofstream out(cut, std::ios::binary);
      out << text.substr(0, static_cast<std::size_t>(fraction * text.size()));
    }
    try {
      SvmClassifier::Load(cut, 4);
      ADD_FAILURE() << "a model cut at " << fraction << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.svm"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(path);
  std::filesystem::remove(cut);
}

TEST(SvmClassifier, BinaryDecisionValueFavoursPositiveLabel) {
  std::vector<std::vector<double>> rows = {{-1, 0}, {-0.9, 0.1}, {-1.1, -0.1},
                                           {1, 0},  {0.9, 0.1},  {1.1, -0.1}};
  std::vector<int> labels = {-1, -1, -1, 1, 1, 1};
  SvmTrainOptions options;
  options.cross_validate = false;
  options.probability = false;
  const SvmClassifier svm = SvmClassifier::Train(rows, labels, options);
  EXPECT_GT(svm.DecisionValue({1, 0}, 1), 0);
  EXPECT_LT(svm.DecisionValue({-1, 0}, 1), 0);
  EXPECT_GT(svm.DecisionValue({-1, 0}, -1), 0);
}

TEST(SvmClassifier, RejectsOneClassAndBadFiles) {
  EXPECT_THROW(SvmClassifier::Train({{0.0}, {1.0}}, {1, 1}, SvmTrainOptions()), ComputationError);
  EXPECT_THROW(SvmClassifier::Load(TempPath("missing.svm"), 4), InputError);
  const auto path = TempPath("corrupt.svm");
  {
    std::ofstream out(path);
    out << "this is not a model\n";
  }
  EXPECT_THROW(SvmClassifier::Load(path, 4), InputError);
  {
    std::ofstream out(path);
    out << "svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 2\ntotal_sv 2\nrho 0\n";
  }
  EXPECT_THROW(SvmClassifier::Load(path, 4), InputError);
  std::filesystem::remove(path);
}

// Model text that the earlier check let through and libsvm's reader misreads: a blank line
// among the vectors of a three-class model crashed it (strtod on a null pointer), a count it
// reads with %d but that is not an integer made it leak the probA and probB it had read.
// Each is refused before libsvm sees it, with the field named.
TEST(SvmClassifier, ModelTextLibsvmWouldMisreadIsRefusedFirst) {
  const std::string three_classes =
      "svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 3\ntotal_sv 3\nrho 0 0 0\n"
      "label 1 2 3\nnr_sv 1 1 1\nSV\n";
  const std::string two_classes =
      "svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 2\ntotal_sv 2\nrho 0.5\n"
      "label 1 -1\nprobA -3\nprobB 0.9\n";
  const struct {
    std::string text;
    std::string field;
  } cases[] = {
      {three_classes + "1 1 1:1\n\n1 1 2:1\n1 1 3:1\n", "SV"},
      {two_classes + "nr_sv 1 1.5\nSV\n1 1:1\n-1 2:1\n", "nr_sv"},
      {two_classes + "nr_sv 1 1 1\nSV\n1 1:1\n-1 2:1\n", "nr_sv"},
      {two_classes + "nr_sv 1 2\nSV\n1 1:1\n-1 2:1\n", "nr_sv"},
      {two_classes + "rho 0.5\nnr_sv 1 1\nSV\n1 1:1\n-1 2:1\n", "rho"},
      {"svm_type c_svc\nkernel_type rbf\ngamma 0.5\nrho 0.5\nnr_class 2\ntotal_sv 2\n"
       "label 1 -1\nnr_sv 1 1\nSV\n1 1:1\n-1 2:1\n",
       "rho"},
      {"svm_type c_svc\nkernel_type rbf\nnr_class 2\ntotal_sv 2\nrho 0.5\nlabel 1 -1\n"
       "nr_sv 1 1\nSV\n1 1:1\n-1 2:1\n",
       "gamma"},
      {two_classes + "nr_sv 1 1\nSV\n1 1:1\n-1 2:\n", "SV"},
      {two_classes + "nr_sv 1 1\nSV\n1 1:1\n-1\v1 2:1\n", ""},
  };
  const auto path = TempPath("misread.svm");
  for (const auto& c : cases) {
    {
      std::ofstream out(path, std::ios::binary);
      out << c.text;
    }
    try {
      SvmClassifier::Load(path, 4);
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find("misread.svm"), std::string::npos) << e.what();
    }
  }
  // The same models as libsvm writes them still load.
  {
    std::ofstream out(path, std::ios::binary);
    out << two_classes << "nr_sv 1 1\nSV\n1 1:1\n-1 2:1\n";
  }
  EXPECT_EQ(SvmClassifier::Load(path, 4).labels().size(), 2u);
  {
    std::ofstream out(path, std::ios::binary);
    out << three_classes << "1 1 1:1\n1 1 2:1\n1 1 3:1\n";
  }
  EXPECT_EQ(SvmClassifier::Load(path, 4).labels().size(), 3u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace viewseq
