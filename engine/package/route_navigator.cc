#include "engine/package/route_navigator.h"

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/geometry/image_warp.h"
#include "engine/io/atomic_file.h"
#include "engine/localization/location_models.h"
#include "engine/localization/markov_filter.h"
#include "engine/package/package_export.h"
#include "engine/package/package_internal.h"
#include "engine/recognition/object_recognizer.h"

namespace viewseq {

struct RouteNavigator::Impl {
  RoutePackageManifest manifest;
  ObjectRecognizer recognizer;
  LocationModels models;
  MarkovFilter filter{1, MarkovFilterOptions()};
  int frame = 0;
};

namespace {

const std::string& FileOf(const RoutePackageContents& package, const std::string& name) {
  auto it = package.files.find(name);
  if (it == package.files.end()) {
    throw InputError("route package", 0, name, "is missing from the package");
  }
  return it->second;
}

}  // namespace

RouteNavigator::RouteNavigator(const RoutePackageContents& package)
    : impl_(std::make_unique<Impl>()) {
  const RoutePackageManifest& m = package.manifest;
  impl_->manifest = m;
  const std::string source = "route package " + m.route_name;
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw InputError(source, 0, field, problem);
  };
  if (!m.localization.is_object()) fail("localization", "must be an object");
  const std::string models_dir =
      m.localization.value("location_models_dir", std::string(kPackageLocationModelsDir));

  // The modules' loaders read files: hand them the package's bytes in a private folder.
  const package_internal::TemporaryFolder folder("navigator");
  WriteFileAtomically(folder.path() / "objects.svm", FileOf(package, m.object_model_file));
  WriteFileAtomically(folder.path() / "objects.svm.json",
                      FileOf(package, m.object_model_file + ".json"));
  const std::string prefix = models_dir + "/";
  for (const auto& [name, data] : package.files) {
    if (name.rfind(prefix, 0) == 0 && name.find('/', prefix.size()) == std::string::npos) {
      WriteFileAtomically(folder.path() / "locations" / name.substr(prefix.size()), data);
    }
  }
  impl_->recognizer = ObjectRecognizer::Load(folder.path() / "objects.svm");
  impl_->models = LocationModels::Load(folder.path() / "locations");

  // Model/grid consistency between the manifest and what the models say about themselves.
  const WindowGrid& grid = impl_->recognizer.grid();
  const PackageWindowGrid& g = m.window_grid;
  if (grid.image_width != g.image_width || grid.image_height != g.image_height ||
      grid.window_px != g.window_width_px || grid.window_px != g.window_height_px) {
    fail("window_grid", "the object model was trained on the grid " + grid.ToString() +
                            ", the manifest says " + std::to_string(g.image_width) + "x" +
                            std::to_string(g.image_height) + "/" +
                            std::to_string(g.window_width_px));
  }
  if (!(impl_->models.grid() == grid)) {
    fail("window_grid", "the location models use the grid " + impl_->models.grid().ToString() +
                            " but the object model uses " + grid.ToString());
  }
  if (impl_->models.LocationCount() != static_cast<int>(m.locations.size())) {
    fail("locations", "the package holds " + std::to_string(impl_->models.LocationCount()) +
                          " location models for " + std::to_string(m.locations.size()) +
                          " locations");
  }
  if (impl_->models.Dimension() != m.location_feature_dim) {
    fail("location_feature_dim",
         "the location models read " + std::to_string(impl_->models.Dimension()) + " values");
  }
  if (impl_->recognizer.scaling().lower != m.feature_scaling.lower ||
      impl_->recognizer.scaling().upper != m.feature_scaling.upper) {
    fail("feature_scaling", "differs from the object model's scaling");
  }
  impl_->filter =
      MarkovFilter(static_cast<int>(m.locations.size()),
                   FilterOptionsFromJson(m.localization.value("filter", nlohmann::json()), source));
}

RouteNavigator::~RouteNavigator() = default;
RouteNavigator::RouteNavigator(RouteNavigator&&) noexcept = default;
RouteNavigator& RouteNavigator::operator=(RouteNavigator&&) noexcept = default;

void RouteNavigator::Reset() {
  impl_->filter.Reset();
  impl_->frame = 0;
}

cv::Mat RouteNavigator::PrepareImage(const cv::Mat& image_bgr, double view_yaw_rad) const {
  if (image_bgr.empty()) throw InputError("empty input image");
  cv::Mat colour = image_bgr;
  if (colour.type() == CV_8UC1) cv::cvtColor(image_bgr, colour, cv::COLOR_GRAY2BGR);
  if (colour.type() == CV_8UC4) cv::cvtColor(image_bgr, colour, cv::COLOR_BGRA2BGR);
  if (colour.type() != CV_8UC3) throw InputError("input images must be 8-bit colour");
  const Camera& camera = impl_->manifest.camera;
  if (colour.cols == camera.width() && colour.rows == camera.height()) return colour;
  if (colour.cols == 2 * colour.rows) {
    // Equirectangular: a virtual pinhole of the package's camera, turned by the yaw (the
    // warp's yaw is positive to the right, headings are positive to the left).
    return ExtractPerspective(colour, Camera::Equirectangular(colour.cols, colour.rows), camera,
                              VirtualViewRotation(-view_yaw_rad));
  }
  const double aspect_in = static_cast<double>(colour.cols) / colour.rows;
  const double aspect_package = static_cast<double>(camera.width()) / camera.height();
  if (std::abs(aspect_in / aspect_package - 1.0) > 0.02) {
    throw InputError("input image of " + std::to_string(colour.cols) + "x" +
                     std::to_string(colour.rows) + " is neither equirectangular (2:1) nor of " +
                     "the package camera's aspect (" + camera.ToString() + ")");
  }
  cv::Mat resized;
  cv::resize(colour, resized, cv::Size(camera.width(), camera.height()), 0, 0,
             colour.cols > camera.width() ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

NavigationStep RouteNavigator::Step(const cv::Mat& view_bgr) {
  const Camera& camera = impl_->manifest.camera;
  if (view_bgr.cols != camera.width() || view_bgr.rows != camera.height() ||
      view_bgr.type() != CV_8UC3) {
    throw InputError("navigation input must be a colour image of " +
                     std::to_string(camera.width()) + "x" + std::to_string(camera.height()) +
                     " (use PrepareImage)");
  }
  const std::vector<WindowRecognition> windows = impl_->recognizer.RecognizeWindows(view_bgr);
  const std::vector<double> encoded = EncodeView(windows, impl_->models.options().encoding);
  NavigationStep step;
  step.frame = impl_->frame++;
  step.likelihoods = impl_->models.Likelihoods(encoded);
  impl_->filter.Step(step.likelihoods);
  step.belief = impl_->filter.belief();
  const auto best = std::max_element(step.belief.begin(), step.belief.end());
  step.best_location = static_cast<int>(best - step.belief.begin());
  step.best_belief = *best;
  return step;
}

double RouteNavigator::LocationHeading(int location) const {
  return impl_->manifest.locations.at(static_cast<std::size_t>(location)).heading_rad;
}

const std::vector<double>& RouteNavigator::belief() const { return impl_->filter.belief(); }

const RoutePackageManifest& RouteNavigator::manifest() const { return impl_->manifest; }

}  // namespace viewseq
