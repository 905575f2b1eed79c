#include "engine/localization/location_models.h"

#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"

namespace viewseq {
namespace {

// Window labels of a view of location `l`: a layout specific to the location with a few
// windows flipped at random.
std::vector<WindowRecognition> MakeView(int l, int windows, Rng& rng, double flip) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<WindowRecognition> out(windows);
  for (int w = 0; w < windows; ++w) {
    int c = (w * (l + 1) / 3 + l) % kObjectClassCount;
    if (u(rng) < flip) c = static_cast<int>(u(rng) * kObjectClassCount) % kObjectClassCount;
    out[w].label = kObjectClasses[c];
    out[w].probabilities.fill(0.05);
    out[w].probabilities[c] = 0.8;
  }
  return out;
}

TEST(LocationModels, OwnLocationScoresHighestAndSurvivesSaveLoad) {
  const int locations = 4, windows = 12;
  const WindowGrid grid(40, 30, 10);
  Rng rng = MakeRng(7);
  std::vector<std::vector<std::vector<double>>> views(locations);
  for (int l = 0; l < locations; ++l) {
    for (int v = 0; v < 5; ++v) {
      views[l].push_back(EncodeView(MakeView(l, windows, rng, 0.1), LocationEncoding::kOneHot));
    }
  }
  const LocationModels models = LocationModels::Train(views, grid, LocationModelsOptions());
  EXPECT_EQ(models.LocationCount(), locations);
  EXPECT_EQ(models.Dimension(), windows * kObjectClassCount);
  int best_is_true = 0, trials = 0;
  for (int l = 0; l < locations; ++l) {
    for (int t = 0; t < 5; ++t) {
      const auto lk =
          models.Likelihoods(EncodeView(MakeView(l, windows, rng, 0.1), LocationEncoding::kOneHot));
      int best = 0;
      for (int k = 1; k < locations; ++k) {
        if (lk[k] > lk[best]) best = k;
      }
      best_is_true += best == l;
      ++trials;
      for (double v : lk) {
        EXPECT_GT(v, 0.0);
        EXPECT_LT(v, 1.0);
      }
    }
  }
  EXPECT_GE(best_is_true, trials - 1);

  const auto dir = std::filesystem::temp_directory_path() / "viewseq_location_models_test";
  std::filesystem::remove_all(dir);
  models.Save(dir);
  const LocationModels loaded = LocationModels::Load(dir);
  const auto probe = EncodeView(MakeView(2, windows, rng, 0.0), LocationEncoding::kOneHot);
  const auto a = models.Likelihoods(probe), b = loaded.Likelihoods(probe);
  for (int l = 0; l < locations; ++l) EXPECT_NEAR(a[l], b[l], 1e-5);
  EXPECT_THROW(loaded.Likelihoods(std::vector<double>(7, 0.0)), InputError);
  std::filesystem::remove(dir / "location_03.model");
  EXPECT_THROW(LocationModels::Load(dir), InputError);
  {
    std::ofstream out(dir / "locations.json");
    out << "{not json";
  }
  EXPECT_THROW(LocationModels::Load(dir), InputError);
  std::filesystem::remove_all(dir);
}

TEST(LocationModels, RefusesBadTrainingInput) {
  const WindowGrid grid(40, 30, 10);
  const std::vector<double> v(60, 0.0);
  EXPECT_THROW(LocationModels::Train({{v}}, grid, LocationModelsOptions()), InputError);
  EXPECT_THROW(LocationModels::Train({{v}, {}}, grid, LocationModelsOptions()), InputError);
  EXPECT_THROW(
      LocationModels::Train({{v}, {std::vector<double>(30, 1.0)}}, grid, LocationModelsOptions()),
      ComputationError);
}

// The fuzzer's findings in tests/fuzz/findings/location_models: members of the wrong type in
// locations.json let nlohmann's type_error escape the reader; each is an InputError now.
TEST(LocationModels, LoadRefusesMembersOfTheWrongType) {
  const auto dir = std::filesystem::temp_directory_path() / "viewseq_location_types_test";
  std::filesystem::create_directories(dir);
  const std::string grid =
      R"("grid": {"image_width": 20, "image_height": 10, "window_px": 10}, "dimension": 10)";
  const struct {
    std::string json;
    std::string field;
  } cases[] = {
      {R"({"format": 1})", "format"},
      {R"({"format": "viewseq-location-models", "locations": "2", )" + grid + "}", "locations"},
      {R"({"format": "viewseq-location-models", "locations": 2, )" + grid +
           R"(, "options": {"decision_scale": "x"}})",
       "options.decision_scale"},
      {R"({"format": "viewseq-location-models", "locations": 2, )" + grid +
           R"(, "options": {"encoding": "none"}})",
       "options.encoding"},
      {R"({"format": "viewseq-location-models", "locations": 2, )" + grid + R"(, "options": 3})",
       "options"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir / "locations.json") << c.json;
    try {
      LocationModels::Load(dir);
      ADD_FAILURE() << "accepted " << c.json;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace viewseq
