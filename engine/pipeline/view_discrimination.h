#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "engine/recognition/object_recognizer.h"

namespace viewseq {

// How well one method's training views tell the route's locations apart by themselves,
// before any location SVM or filter: each test input is compared with every training view
// by the share of windows whose recognised classes are equal, and the most alike view names
// a location. Separates "the views do not look like their place" from "the SVMs learn the
// wrong thing from them".
struct ViewDiscrimination {
  int inputs = 0;
  // Inputs whose most alike view is one of their own location's, alone (a tie with a view
  // of another location does not count), in %.
  double nearest_view_accuracy = 0;
  // Of the other inputs, where the most alike view belongs: the location before, the one
  // after (in route order), or any other.
  int nearest_previous = 0;
  int nearest_next = 0;
  int nearest_elsewhere = 0;
  // Means over the inputs of the best agreement (share of windows, 0-1) with the views of
  // their own location and with those of the neighbouring locations (before or after, the
  // better of the two). NaN when there are no inputs.
  double own_agreement = 0;
  double neighbour_agreement = 0;

  nlohmann::json ToJson() const;
};

// `tests[i]` holds the windows of input i, `true_location[i]` its location, `views[l]` the
// windows of each training view of location l. Inputs whose location has no view, and views
// whose window count differs from the input's, are left out. Throws InputError when
// `tests` and `true_location` differ in size.
ViewDiscrimination MeasureViewDiscrimination(
    const std::vector<std::vector<WindowRecognition>>& tests, const std::vector<int>& true_location,
    const std::vector<std::vector<std::vector<WindowRecognition>>>& views);

}  // namespace viewseq
