#include "engine/synthesis/route_views.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"
#include "engine/route/route.h"

namespace viewseq {
namespace {

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) throw IoError("cannot write '" + path.string() + "'");
}

double DistanceToKeyframes(const std::vector<Keyframe>& keyframes, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Keyframe& k : keyframes) {
    best = std::min(best, (k.world_from_cam.translation - p).head<2>().norm());
  }
  return best;
}

std::string Number(double value, int precision = 4) {
  if (!std::isfinite(value)) return "";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

}  // namespace

void RouteViewsOptions::Check() const {
  CheckOption(proposed || scaling, "proposed/scaling", "at least one method must be chosen");
  CheckOption(threads >= 0, "threads", "must not be negative");
  placement.Check();
}

std::vector<std::string> CheckRouteAgainstMap(const Route& route, const Map& map, double margin_m) {
  std::vector<std::string> warnings = ValidateRoute(route);
  if (map.points.empty() && map.keyframes.empty()) return warnings;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const MapPoint& p : map.points) {
    lo = lo.cwiseMin(p.point_in_world.head<2>());
    hi = hi.cwiseMax(p.point_in_world.head<2>());
  }
  for (const Keyframe& k : map.keyframes) {
    lo = lo.cwiseMin(k.world_from_cam.translation.head<2>());
    hi = hi.cwiseMax(k.world_from_cam.translation.head<2>());
  }
  for (std::size_t i = 0; i < route.vertices.size(); ++i) {
    const Eigen::Vector2d& v = route.vertices[i];
    if (!v.allFinite()) continue;
    if ((v.array() < lo.array() - margin_m).any() || (v.array() > hi.array() + margin_m).any()) {
      std::ostringstream out;
      out << "route '" << route.name << "': vertex " << i << " (" << v.x() << ", " << v.y()
          << ") lies outside the map (more than " << margin_m << " m beyond its extent)";
      warnings.push_back(out.str());
    }
  }
  return warnings;
}

RouteViewsResult GenerateRouteViews(const ViewSynthesizer& proposed,
                                    const ScalingSynthesizer* scaling, const Route& route,
                                    const std::vector<Location>& locations,
                                    const RouteViewsOptions& options,
                                    const std::filesystem::path& out_dir,
                                    const ActualViewFunction& actual, const Progress& progress) {
  options.Check();
  if (options.scaling && !scaling) {
    throw InputError("generate: the scaling method was chosen without a scaling synthesizer");
  }
  RouteViewsResult result;
  result.locations.resize(locations.size());
  AtomicDirectory staging(out_dir);
  const std::filesystem::path root = staging.staging();
  const int window_px = proposed.options().window_px;
  const Camera camera = proposed.options().camera;
  std::mutex mutex;
  std::size_t done = 0;
  ParallelFor(
      locations.size(),
      [&](std::size_t i) {
        progress.ThrowIfCancelled();
        const Location& location = locations[i];
        LocationViewResult& row = result.locations[i];
        row.location = location;
        row.distance_to_acquisition_m =
            DistanceToKeyframes(proposed.keyframes(), location.world_from_cam.translation);
        const std::filesystem::path dir = root / location.id;
        std::filesystem::create_directories(dir);
        std::vector<Rigid3d> poses = {location.world_from_cam};
        if (options.training_views) {
          for (const Rigid3d& p : TrainingViewpoints(route, location, options.placement)) {
            poses.push_back(p);
          }
        }
        ActualView truth;
        if (actual) {
          truth = actual(location.world_from_cam, camera);
          WritePng(dir / "actual.png", truth.image);
          if (!truth.labels.empty()) WritePng(dir / "actual_labels.png", truth.labels);
        }
        std::vector<std::string> warnings;
        for (std::size_t v = 0; v < poses.size(); ++v) {
          const std::string prefix = v == 0 ? "" : "train_" + std::to_string(v - 1) + "_";
          if (options.proposed) {
            const GeneratedView view = proposed.Generate(poses[v]);
            WritePng(dir / (prefix + "proposed.png"), view.image);
            if (!view.labels.empty()) WritePng(dir / (prefix + "proposed_labels.png"), view.labels);
            if (v == 0) {
              WriteJsonFileAtomically(dir / "records.json", GeneratedViewRecordsToJson(view));
              row.proposed_unfilled_pixels = view.unfilled_pixels;
              row.proposed_empty_windows = view.empty_windows;
              row.proposed_ms = view.timings.total_ms;
              for (const std::string& w : view.warnings) warnings.push_back(location.id + ": " + w);
              if (actual) {
                row.proposed = CompareViews(view.image, truth.image, view.labels, truth.labels,
                                            window_px, view.unfilled_pixels);
              }
            }
          }
          if (options.scaling) {
            const GeneratedView view = scaling->Generate(poses[v], camera);
            WritePng(dir / (prefix + "scaling.png"), view.image);
            if (!view.labels.empty()) WritePng(dir / (prefix + "scaling_labels.png"), view.labels);
            if (v == 0 && actual) {
              row.scaling = CompareViews(view.image, truth.image, view.labels, truth.labels,
                                         window_px, view.unfilled_pixels);
            }
          }
        }
        std::lock_guard<std::mutex> lock(mutex);
        for (const std::string& w : warnings) result.warnings.push_back(w);
        ++done;
        progress.Update(double(done) / locations.size(), "generating views");
      },
      options.threads);

  // Location list and, with an actual world, the quality table.
  nlohmann::json index = LocationsToJson(route, options.placement, locations);
  WriteJsonFileAtomically(root / "locations.json", index);
  if (actual) {
    std::ostringstream csv;
    csv << "location,x,y,heading_deg,distance_to_acquisition_m,proposed_psnr_db,proposed_ssim,"
           "proposed_label_agreement,proposed_filled_fraction,scaling_psnr_db,scaling_ssim,"
           "scaling_label_agreement\n";
    nlohmann::json rows = nlohmann::json::array();
    double sums[6] = {0, 0, 0, 0, 0, 0};
    int n_proposed = 0, n_scaling = 0, proposed_wins_far = 0, far = 0;
    for (const LocationViewResult& r : result.locations) {
      const Location& l = r.location;
      csv << l.id << "," << Number(l.position.x(), 3) << "," << Number(l.position.y(), 3) << ","
          << Number(RadToDeg(l.heading_rad), 2) << "," << Number(r.distance_to_acquisition_m, 3);
      nlohmann::json row = {{"location", l.id},
                            {"position", {l.position.x(), l.position.y()}},
                            {"heading_deg", RadToDeg(l.heading_rad)},
                            {"distance_to_acquisition_m", r.distance_to_acquisition_m}};
      if (r.proposed) {
        csv << "," << Number(r.proposed->psnr_db, 3) << "," << Number(r.proposed->ssim) << ","
            << Number(r.proposed->label_agreement) << "," << Number(r.proposed->filled_fraction);
        row["proposed"] = ViewQualityToJson(*r.proposed);
        sums[0] += r.proposed->psnr_db;
        sums[1] += r.proposed->ssim;
        sums[2] += std::max(0.0, r.proposed->label_agreement);
        ++n_proposed;
      } else {
        csv << ",,,,";
      }
      if (r.scaling) {
        csv << "," << Number(r.scaling->psnr_db, 3) << "," << Number(r.scaling->ssim) << ","
            << Number(r.scaling->label_agreement);
        row["scaling"] = ViewQualityToJson(*r.scaling);
        sums[3] += r.scaling->psnr_db;
        sums[4] += r.scaling->ssim;
        sums[5] += std::max(0.0, r.scaling->label_agreement);
        ++n_scaling;
      } else {
        csv << ",,,";
      }
      if (r.proposed && r.scaling && r.distance_to_acquisition_m >= 5.0) {
        ++far;
        proposed_wins_far += r.proposed->ssim > r.scaling->ssim;
      }
      csv << "\n";
      rows.push_back(row);
    }
    nlohmann::json summary = {{"locations", result.locations.size()},
                              {"far_locations", far},
                              {"proposed_ssim_wins_far", proposed_wins_far}};
    if (n_proposed) {
      summary["proposed"] = {{"mean_psnr_db", sums[0] / n_proposed},
                             {"mean_ssim", sums[1] / n_proposed},
                             {"mean_label_agreement", sums[2] / n_proposed}};
    }
    if (n_scaling) {
      summary["scaling"] = {{"mean_psnr_db", sums[3] / n_scaling},
                            {"mean_ssim", sums[4] / n_scaling},
                            {"mean_label_agreement", sums[5] / n_scaling}};
    }
    WriteFileAtomically(root / "quality.csv", csv.str());
    WriteJsonFileAtomically(root / "quality.json", {{"format", "viewseq-view-quality"},
                                                    {"version", 1},
                                                    {"route", route.name},
                                                    {"window_px", window_px},
                                                    {"rows", rows},
                                                    {"summary", summary}});
  }
  progress.ThrowIfCancelled();
  staging.Commit();
  for (const std::string& w : result.warnings) LogWarning(w);
  return result;
}

}  // namespace viewseq
