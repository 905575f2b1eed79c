// A small but complete route package for tests: three locations with two real PNG views each,
// an object model over four features and location models over the grid's one-hot window
// labels, all trained with libsvm. Shared by the package tests and the studio's widget tests.
#pragma once

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <libsvm/svm.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/package/route_package.h"

namespace viewseq::test {

// Trains a real RBF C-SVC with libsvm on random points labelled by `label_of` and returns its
// text model.
template <typename LabelOf>
std::string TrainLibsvmText(int dimension, int samples, unsigned seed, LabelOf label_of) {
  svm_set_print_string_function([](const char*) {});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<std::vector<svm_node>> rows(samples);
  std::vector<double> labels(samples);
  std::vector<svm_node*> pointers(samples);
  for (int i = 0; i < samples; ++i) {
    std::vector<double> x(dimension);
    for (int d = 0; d < dimension; ++d) {
      x[d] = uniform(rng);
      rows[i].push_back({d + 1, x[d]});
    }
    rows[i].push_back({-1, 0});
    labels[i] = label_of(x);
    pointers[i] = rows[i].data();
  }
  svm_problem problem{samples, labels.data(), pointers.data()};
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = RBF;
  param.gamma = 1.0 / dimension;
  param.C = 4;
  param.cache_size = 10;
  param.eps = 1e-3;
  param.shrinking = 1;
  svm_model* model = svm_train(&problem, &param);
  static std::atomic<int> counter{0};
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("viewseq_fixture_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".svm");
  const bool saved = svm_save_model(file.c_str(), model) == 0;
  svm_free_and_destroy_model(&model);
  if (!saved) throw IoError(file.string() + ": cannot write the test model");
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  std::filesystem::remove(file);
  return text;
}

// A view of location `l`, number `v`: a PNG of the camera's size in a colour of its own.
inline std::string FixtureViewPng(const Camera& camera, int l, int v) {
  const cv::Mat image(camera.height(), camera.width(), CV_8UC3,
                      cv::Scalar(40.0 + 70 * l, 60.0 + 90 * v, 200.0 - 60 * l));
  std::vector<unsigned char> png;
  cv::imencode(".png", image, png);
  return std::string(png.begin(), png.end());
}

inline RoutePackageContents MakeTestPackageContents() {
  RoutePackageContents contents;
  RoutePackageManifest& m = contents.manifest;
  m.generator = "viewseq test";
  m.route_name = "test";
  m.route_polyline = {{0, 0}, {20, 0}, {20, 10}};
  m.placement_spacing_m = 10.0;
  m.camera = Camera::PinholeFromHfov(64, 48, 80);
  m.window_grid = {64, 48, 4, 3, 16, 16};
  m.object_classes.assign(kObjectClasses.begin(), kObjectClasses.end());
  m.feature_scaling.feature_names = {"r", "g", "b", "edge"};
  m.feature_scaling.lower = {0, 0, 0, 0};
  m.feature_scaling.upper = {1, 1, 1, 0.5};
  m.location_feature_dim = m.window_grid.CellCount() * kObjectClassCount;
  m.view_method = "proposed";
  m.source_map_id = "map-1234";
  m.localization = {{"filter", {{"p_stay", 0.6}}}};
  m.evaluation = {{"recognition_rate", 100.0}};
  m.settings = {{"synthesis", {{"line_of_sight_nearest", 16}}}};
  contents.files[m.object_model_file] = TrainLibsvmText(4, 60, 1, [](const auto& x) {
    return 1.0 + (x[0] > 0 ? 1 : 0) + (x[1] > 0 ? 2 : 0);  // labels 1..4
  });
  for (int l = 0; l < 3; ++l) {
    PackageLocation location;
    location.id = l;
    location.name = "P0" + std::to_string(l);
    location.position_index = l;
    location.world_from_cam = WorldFromCamFromHeading(Eigen::Vector3d(10.0 * l, 0, 1.2), 0);
    location.distance_along_route_m = 10.0 * l;
    for (int v = 0; v < 2; ++v) {
      const std::string view = "views/" + location.name + "/" + std::to_string(v) + ".png";
      location.view_files.push_back(view);
      contents.files[view] = FixtureViewPng(m.camera, l, v);
    }
    location.model_file = "models/location_" + std::to_string(l) + ".svm";
    contents.files[location.model_file] = TrainLibsvmText(
        m.location_feature_dim, 30, 10 + l,
        [l](const auto& x) { return x[static_cast<std::size_t>(l)] > 0 ? 1.0 : -1.0; });
    m.locations.push_back(location);
  }
  return contents;
}

}  // namespace viewseq::test
