#include "engine/pipeline/study.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace viewseq {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Unknown or impossible bands and zero seeds are refused before anything runs.
TEST(Study, OptionsRefuseBadBandsAndSeeds) {
  StudyOptions o = StudyOptions::Quick();
  EXPECT_NO_THROW(o.Check());
  o.bands_m = {3, 45};  // farther than the square allows
  EXPECT_THROW(o.Check(), OptionsError);
  o.bands_m = {3, 3};
  EXPECT_THROW(o.Check(), OptionsError);
  o.bands_m = {-1};
  EXPECT_THROW(o.Check(), OptionsError);
  o = StudyOptions::Quick();
  o.seeds = 0;
  EXPECT_THROW(o.Check(), OptionsError);
  const auto dir = TempDir("viewseq_study_options");
  EXPECT_THROW(RunStudy(o, dir, Progress()), OptionsError);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

// A seed that fails fails the study with its seed named, and no report is left behind.
TEST(Study, FailedSeedIsNamedAndLeavesNoReport) {
  StudyOptions o = StudyOptions::Quick();
  o.seeds = 1;
  o.first_seed = 4;
  o.bands_m = {3};
  o.include_test_route = false;
  o.experiment.acquisition_frames = 1;  // one frame: nothing to map
  const auto dir = TempDir("viewseq_study_failed");
  try {
    RunStudy(o, dir, Progress());
    FAIL() << "the study should have failed";
  } catch (const ComputationError& e) {
    EXPECT_NE(std::string(e.what()).find("seed 4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json"));
  EXPECT_FALSE(std::filesystem::exists(dir));
}

// Two bands of one quick seed: orderings that must hold on any seed. What the acquisition saw
// does not grow with the distance from its road; near the road, the generated views localise
// better than the scaled ones; the actual views localise; every rung's figures are in the
// report.
TEST(Study, QuickBandsKeepTheirOrderings) {
  StudyOptions o = StudyOptions::Quick();
  o.seeds = 1;
  o.bands_m = {3, 20};
  o.include_test_route = false;
  const auto dir = TempDir("viewseq_study_quick");
  const StudyReport report = RunStudy(o, dir, Progress());
  ASSERT_TRUE(report.complete);
  std::printf("%s", report.ToMarkdown().c_str());
  ASSERT_EQ(report.seeds.size(), 1u);
  ASSERT_EQ(report.seeds[0].routes.size(), 2u);
  const StudyRoute& near = report.seeds[0].routes[0];
  const StudyRoute& far = report.seeds[0].routes[1];
  EXPECT_GE(near.locations, 12);
  EXPECT_GE(far.locations, 12);
  EXPECT_GE(near.seen_fraction, far.seen_fraction);
  EXPECT_GT(near.seen_fraction, 0.9);
  auto rate = [](const StudyRoute& r, StudyRung rung) {
    return r.rungs[static_cast<int>(rung)].highest_score_rate;
  };
  EXPECT_GT(rate(near, StudyRung::kProduct), rate(near, StudyRung::kScaling));
  // The rungs that split the map's share: true points at the map's count, dense points at the
  // map's poses; both carry the geometry the scaled views lack.
  EXPECT_GT(rate(near, StudyRung::kSparseTruePoints), rate(near, StudyRung::kScaling));
  EXPECT_GT(rate(near, StudyRung::kDenseAtMapPoses), rate(near, StudyRung::kScaling));
  EXPECT_GE(rate(near, StudyRung::kActual), 80.0);
  EXPECT_GE(rate(near, StudyRung::kInformationBound), 70.0);
  EXPECT_GT(report.seeds[0].dense_map_points, 10 * report.seeds[0].map_points);
  const nlohmann::json json = nlohmann::json::parse(ReadFileToString(dir / "report.json"));
  EXPECT_TRUE(json["complete"].get<bool>());
  EXPECT_EQ(json["seeds"][0]["routes"].size(), 2u);
  for (int k = 0; k < kStudyRungCount; ++k) {
    EXPECT_TRUE(
        json["seeds"][0]["routes"][0]["rungs"].contains(StudyRungName(static_cast<StudyRung>(k))))
        << k;
  }
  for (const char* file : {"report.md", "curve_highest_score_rate.png", "seen_fraction.png",
                           "strip_3.png", "strip_20.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "work"));
  std::filesystem::remove_all(dir);
}

TEST(Study, MeanIntervalIsStudentT) {
  const MeanInterval one = MeanWithInterval({50});
  EXPECT_DOUBLE_EQ(one.mean, 50);
  EXPECT_DOUBLE_EQ(one.half_width, 0);
  // Five values with sample sd 1: half-width t(0.975, 4) / sqrt(5).
  const MeanInterval five = MeanWithInterval({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(five.mean, 3);
  EXPECT_NEAR(five.half_width, 2.776 * std::sqrt(2.5) / std::sqrt(5.0), 1e-9);
}

}  // namespace
}  // namespace viewseq
