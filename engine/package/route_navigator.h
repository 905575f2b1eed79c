#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/package/route_package.h"

namespace viewseq {

// The result of one navigation-phase step.
struct NavigationStep {
  int frame = 0;                    // 0-based count of steps since the last Reset
  int best_location = -1;           // id of the location with the highest belief
  double best_belief = 0;           // its belief
  std::vector<double> belief;       // belief of every location (sums to 1)
  std::vector<double> likelihoods;  // localization SVM likelihoods of this image, per location
};

// The navigation phase against a route package: for each input image, object recognition
// per window, the localization SVMs, and a Markov update of the belief over the locations,
// with the models and options the package carries. Not thread-safe: one sequence at a time.
class RouteNavigator {
 public:
  // Loads the models of a validated package. Throws InputError when a model cannot be loaded.
  explicit RouteNavigator(const RoutePackageContents& package);
  ~RouteNavigator();
  RouteNavigator(RouteNavigator&&) noexcept;
  RouteNavigator& operator=(RouteNavigator&&) noexcept;

  // Back to the initial (uniform) belief.
  void Reset();

  // Turns an input image into the package's view: an equirectangular image (2:1) is cut to
  // the package camera looking `view_yaw_rad` to the left of the image's forward direction
  // (0 = the image centre); a pinhole image of another size is resized. Throws InputError when
  // the image is empty.
  cv::Mat PrepareImage(const cv::Mat& image_bgr, double view_yaw_rad = 0.0) const;

  // One step with an image already in the package's camera (see PrepareImage): window
  // recognition, the location SVMs' likelihoods, one Markov step (prediction with the
  // package's motion model, then correction). Throws InputError when the image does not have
  // the camera's size.
  NavigationStep Step(const cv::Mat& view_bgr);

  // The heading (map frame, counter-clockwise from +x) of a location.
  double LocationHeading(int location) const;
  const std::vector<double>& belief() const;

  const RoutePackageManifest& manifest() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace viewseq
