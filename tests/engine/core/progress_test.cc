#include "engine/core/progress.h"

#include <atomic>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"

namespace viewseq {

TEST(Progress, SubRangeMapsIntoParentRange) {
  std::vector<double> seen;
  Progress progress([&](double f, const std::string&) { seen.push_back(f); }, {});
  progress.Sub(0.5, 1.0).Update(0.5, "half");
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_DOUBLE_EQ(seen[0], 0.75);
}

TEST(Progress, CancelledTokenThrowsOnUpdate) {
  CancellationToken token;
  Progress progress(nullptr, token);
  EXPECT_NO_THROW(progress.Update(0.1, "a"));
  token.Cancel();
  EXPECT_THROW(progress.Update(0.2, "a"), CancelledError);
}

TEST(ParallelFor, VisitsEveryIndexOnceAndRethrows) {
  std::vector<std::atomic<int>> hits(1000);
  ParallelFor(
      hits.size(), [&](std::size_t i) { hits[i]++; }, 4);
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_THROW(ParallelFor(
                   10,
                   [](std::size_t i) {
                     if (i == 3) throw InputError("x");
                   },
                   2),
               InputError);
}

TEST(InputError, NamesFileLineAndField) {
  InputError error("a.csv", 7, "yaw", "is not a number");
  EXPECT_STREQ(error.what(), "a.csv:7: field 'yaw': is not a number");
}

TEST(Options, CheckOptionThrowsWithFieldName) {
  EXPECT_THROW(CheckOption(false, "spacing_m", "must be positive"), OptionsError);
  try {
    CheckOption(false, "spacing_m", "must be positive");
  } catch (const OptionsError& e) {
    EXPECT_NE(std::string(e.what()).find("spacing_m"), std::string::npos);
  }
}

TEST(Rng, SameSeedSameStream) {
  Rng a = MakeRng(5, 1), b = MakeRng(5, 1), c = MakeRng(5, 2);
  EXPECT_EQ(a(), b());
  EXPECT_NE(MakeRng(5, 1)(), c());
}

TEST(Log, SinkReceivesMessages) {
  std::vector<std::string> messages;
  SetLogSink([&](LogLevel, const std::string& m) { messages.push_back(m); });
  LogWarning("hello");
  SetLogSink(nullptr);
  LogWarning("dropped");
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0], "hello");
}

}  // namespace viewseq
