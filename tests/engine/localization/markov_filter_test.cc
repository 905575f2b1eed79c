#include "engine/localization/markov_filter.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/localization/localization_metrics.h"

namespace viewseq {
namespace {

TEST(MarkovFilter, MatchesHandComputedBeliefs) {
  MarkovFilterOptions options;
  options.p_stay = 0.5;
  options.p_advance = 0.4;  // p_other 0.1, spread 0.05 to each of the two others
  MarkovFilter filter(3, options);
  filter.Step({0.8, 0.1, 0.1});  // first step: no prediction; uniform prior cancels
  EXPECT_NEAR(filter.belief()[0], 0.8, 1e-12);
  EXPECT_NEAR(filter.belief()[1], 0.1, 1e-12);
  EXPECT_NEAR(filter.belief()[2], 0.1, 1e-12);
  filter.Predict();
  // 0: 0.8*0.5 + 0.1*0.05 + 0.1*0.05; 1: 0.8*0.4 + 0.8*0.05 + 0.1*0.5 + 0.1*0.05;
  // 2: 0.8*0.05 + 0.1*0.4 + 0.1*0.05 + 0.1*(0.5+0.4) (the last location cannot advance).
  EXPECT_NEAR(filter.belief()[0], 0.41, 1e-12);
  EXPECT_NEAR(filter.belief()[1], 0.415, 1e-12);
  EXPECT_NEAR(filter.belief()[2], 0.175, 1e-12);
  filter.Correct({0.1, 0.5, 0.2});
  const double sum = 0.041 + 0.2075 + 0.035;
  EXPECT_NEAR(filter.belief()[0], 0.041 / sum, 1e-12);
  EXPECT_NEAR(filter.belief()[1], 0.2075 / sum, 1e-12);
  EXPECT_NEAR(filter.belief()[2], 0.035 / sum, 1e-12);
}

TEST(MarkovFilter, FloorKeepsLocationsAliveAndWrapAdvances) {
  MarkovFilterOptions options;
  options.p_stay = 0.0;
  options.p_advance = 1.0;
  options.wrap_around = true;
  options.likelihood_floor = 1e-3;
  MarkovFilter filter(2, options);
  filter.SetBelief({1.0, 0.0});
  filter.Predict();
  EXPECT_NEAR(filter.belief()[1], 1.0, 1e-12);
  filter.Predict();
  EXPECT_NEAR(filter.belief()[0], 1.0, 1e-12);
  filter.SetBelief({0.5, 0.5});
  filter.Correct({0.0, 1.0});
  EXPECT_NEAR(filter.belief()[0], 1e-3 / (1.0 + 1e-3), 1e-12);
  EXPECT_THROW(filter.Correct({1.0}), InputError);
  options.p_stay = 0.7;
  EXPECT_THROW(MarkovFilter(2, options), OptionsError);
}

TEST(LocalizationMetrics, CountsRecognitionAndHighestScore) {
  const std::vector<std::vector<double>> beliefs = {{0.7, 0.2, 0.1},
                                                    {0.4, 0.5, 0.1},
                                                    {0.0005, 0.9995, 0.0},
                                                    {0.5, 0.4995, 0.0005},
                                                    {0.5, 0.5, 0.0}};
  const std::vector<int> truth = {0, 0, 1, 2, 0};
  const LocalizationMetrics m = ComputeLocalizationMetrics(beliefs, truth, 3, 1e-3);
  EXPECT_EQ(m.inputs, 5);
  EXPECT_DOUBLE_EQ(m.recognition_rate, 100.0 * 4 / 5);    // input 3: 0.0005 <= epsilon
  EXPECT_DOUBLE_EQ(m.highest_score_rate, 100.0 * 2 / 5);  // a tie does not count
  ASSERT_EQ(m.per_location.size(), 3u);
  EXPECT_EQ(m.per_location[0].inputs, 3);
  EXPECT_EQ(m.per_location[0].recognized, 3);
  EXPECT_EQ(m.per_location[0].highest, 1);
  EXPECT_NEAR(m.per_location[0].mean_belief, (0.7 + 0.4 + 0.5) / 3, 1e-12);
  EXPECT_EQ(m.per_location[2].recognized, 0);
  EXPECT_THROW(ComputeLocalizationMetrics(beliefs, {0, 1}, 3, 1e-3), InputError);
  EXPECT_THROW(ComputeLocalizationMetrics({{1.0, 0.0}}, {5}, 2, 1e-3), InputError);
}

}  // namespace
}  // namespace viewseq
