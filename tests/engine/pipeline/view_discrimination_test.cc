#include "engine/pipeline/view_discrimination.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace viewseq {
namespace {

// A view of four windows with the given classes.
std::vector<WindowRecognition> View(std::initializer_list<ObjectClass> classes) {
  std::vector<WindowRecognition> windows;
  for (ObjectClass c : classes) {
    WindowRecognition w;
    w.label = c;
    windows.push_back(w);
  }
  return windows;
}

const ObjectClass S = ObjectClass::kSky;
const ObjectClass T = ObjectClass::kTree;
const ObjectClass B = ObjectClass::kBuilding;
const ObjectClass U = ObjectClass::kUniform;

// Three locations, two views each, alike within a location and different between them.
std::vector<std::vector<std::vector<WindowRecognition>>> RouteViews() {
  return {{View({S, S, U, U}), View({S, T, U, U})},
          {View({B, B, U, U}), View({B, S, U, U})},
          {View({T, T, T, U}), View({T, T, U, U})}};
}

TEST(ViewDiscrimination, InputsLikeTheirOwnViewsAreAllNearest) {
  const auto views = RouteViews();
  const ViewDiscrimination d = MeasureViewDiscrimination(
      {View({S, S, U, U}), View({B, B, U, U}), View({T, T, T, U})}, {0, 1, 2}, views);
  EXPECT_EQ(d.inputs, 3);
  EXPECT_DOUBLE_EQ(d.nearest_view_accuracy, 100.0);
  EXPECT_EQ(d.nearest_previous + d.nearest_next + d.nearest_elsewhere, 0);
  EXPECT_DOUBLE_EQ(d.own_agreement, 1.0);
  // The best neighbour view of location 0's input agrees on three windows (B S U U against
  // S S U U), of location 1's on two, of location 2's on one.
  EXPECT_NEAR(d.neighbour_agreement, (0.75 + 0.5 + 0.25) / 3, 1e-12);
}

TEST(ViewDiscrimination, AMissIsPutWhereTheMostAlikeViewIs) {
  const auto views = RouteViews();
  // Input of location 1 that looks like location 0; of location 1 like location 2; of
  // location 2 like location 0 (not a neighbour).
  const ViewDiscrimination d = MeasureViewDiscrimination(
      {View({S, S, U, U}), View({T, T, T, U}), View({S, T, U, U})}, {1, 1, 2}, views);
  EXPECT_EQ(d.inputs, 3);
  EXPECT_DOUBLE_EQ(d.nearest_view_accuracy, 0.0);
  EXPECT_EQ(d.nearest_previous, 1);
  EXPECT_EQ(d.nearest_next, 1);
  EXPECT_EQ(d.nearest_elsewhere, 1);
}

TEST(ViewDiscrimination, ATieWithAnotherLocationIsAMiss) {
  const std::vector<std::vector<std::vector<WindowRecognition>>> views = {{View({S, S, U, U})},
                                                                          {View({S, S, U, U})}};
  const ViewDiscrimination d = MeasureViewDiscrimination({View({S, S, U, U})}, {1}, views);
  EXPECT_DOUBLE_EQ(d.nearest_view_accuracy, 0.0);
  EXPECT_EQ(d.nearest_previous, 1);
}

TEST(ViewDiscrimination, InputsWithoutComparableViewsAreLeftOut) {
  const auto views = RouteViews();
  // A location outside the route, and an input of another window count.
  const ViewDiscrimination d =
      MeasureViewDiscrimination({View({S, S, U, U}), View({S, S, U})}, {7, 0}, views);
  EXPECT_EQ(d.inputs, 0);
  EXPECT_TRUE(std::isnan(d.nearest_view_accuracy));
  EXPECT_TRUE(d.ToJson()["nearest_view_accuracy"].is_null());
}

TEST(ViewDiscrimination, InputsAndTrueLocationsMustPair) {
  EXPECT_THROW(MeasureViewDiscrimination({View({S, S, U, U})}, {}, RouteViews()), InputError);
}

}  // namespace
}  // namespace viewseq
