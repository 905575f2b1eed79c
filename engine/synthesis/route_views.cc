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

// What every location's views are generated with (shared, read-only, by all threads).
struct LocationRenderer {
  const ViewSynthesizer& proposed;
  const ScalingSynthesizer* scaling;
  const Route& route;
  const RouteViewsOptions& options;
  const ActualViewFunction& actual;
  const Camera& camera;
  int window_px;
};

// The location's own pose first, then (if asked for) its training viewpoints.
std::vector<Rigid3d> PosesToRender(const LocationRenderer& renderer, const Location& location) {
  std::vector<Rigid3d> poses = {location.world_from_cam};
  if (renderer.options.training_views) {
    for (const Rigid3d& p :
         TrainingViewpoints(renderer.route, location, renderer.options.placement)) {
      poses.push_back(p);
    }
  }
  return poses;
}

// The proposed method's view of pose `v`; only the location's own pose (v == 0) gives the
// records, the figures of the row and the comparison with the actual view.
void RenderProposedView(const LocationRenderer& renderer, const Location& location,
                        const Rigid3d& pose, std::size_t v, const std::filesystem::path& dir,
                        const std::string& prefix, const ActualView& truth, LocationViewResult& row,
                        std::vector<std::string>& warnings) {
  const GeneratedView view = renderer.proposed.Generate(pose);
  WritePng(dir / (prefix + "proposed.png"), view.image);
  if (!view.labels.empty()) WritePng(dir / (prefix + "proposed_labels.png"), view.labels);
  if (v == 0) {
    WriteJsonFileAtomically(dir / "records.json", GeneratedViewRecordsToJson(view));
    row.proposed_unfilled_pixels = view.unfilled_pixels;
    row.proposed_empty_windows = view.empty_windows;
    row.proposed_ms = view.timings.total_ms;
    for (const std::string& w : view.warnings) warnings.push_back(location.id + ": " + w);
    if (renderer.actual) {
      row.proposed = CompareViews(view.image, truth.image, view.labels, truth.labels,
                                  renderer.window_px, view.unfilled_pixels);
    }
  }
}

// The scaling method's view of pose `v`, compared with the actual view at the location's own
// pose.
void RenderScalingView(const LocationRenderer& renderer, const Rigid3d& pose, std::size_t v,
                       const std::filesystem::path& dir, const std::string& prefix,
                       const ActualView& truth, LocationViewResult& row) {
  const GeneratedView view = renderer.scaling->Generate(pose, renderer.camera);
  WritePng(dir / (prefix + "scaling.png"), view.image);
  if (!view.labels.empty()) WritePng(dir / (prefix + "scaling_labels.png"), view.labels);
  if (v == 0 && renderer.actual) {
    row.scaling = CompareViews(view.image, truth.image, view.labels, truth.labels,
                               renderer.window_px, view.unfilled_pixels);
  }
}

// Writes every view of one location into its folder under `root` and fills in its row;
// returns the location's warnings (added to the result under the caller's lock).
std::vector<std::string> RenderLocation(const LocationRenderer& renderer, const Location& location,
                                        const std::filesystem::path& root,
                                        LocationViewResult& row) {
  row.location = location;
  row.distance_to_acquisition_m =
      DistanceToKeyframes(renderer.proposed.keyframes(), location.world_from_cam.translation);
  const std::filesystem::path dir = root / location.id;
  std::filesystem::create_directories(dir);
  const std::vector<Rigid3d> poses = PosesToRender(renderer, location);
  ActualView truth;
  if (renderer.actual) {
    truth = renderer.actual(location.world_from_cam, renderer.camera);
    WritePng(dir / "actual.png", truth.image);
    if (!truth.labels.empty()) WritePng(dir / "actual_labels.png", truth.labels);
  }
  std::vector<std::string> warnings;
  for (std::size_t v = 0; v < poses.size(); ++v) {
    const std::string prefix = v == 0 ? "" : "train_" + std::to_string(v - 1) + "_";
    if (renderer.options.proposed) {
      RenderProposedView(renderer, location, poses[v], v, dir, prefix, truth, row, warnings);
    }
    if (renderer.options.scaling) RenderScalingView(renderer, poses[v], v, dir, prefix, truth, row);
  }
  return warnings;
}

// Running sums of the quality table: sums of the proposed method's PSNR, SSIM and label
// agreement, then the scaling method's, and the far locations where the proposed wins.
struct QualityTotals {
  double sums[6] = {0, 0, 0, 0, 0, 0};
  int n_proposed = 0, n_scaling = 0, proposed_wins_far = 0, far = 0;
};

// One location's line of quality.csv (appended to `csv`) and its entry of quality.json.
nlohmann::json QualityRow(const LocationViewResult& r, std::ostringstream& csv,
                          QualityTotals& totals) {
  double* sums = totals.sums;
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
    ++totals.n_proposed;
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
    ++totals.n_scaling;
  } else {
    csv << ",,,";
  }
  if (r.proposed && r.scaling && r.distance_to_acquisition_m >= 5.0) {
    ++totals.far;
    totals.proposed_wins_far += r.proposed->ssim > r.scaling->ssim;
  }
  csv << "\n";
  return row;
}

// The means over the locations each method has figures for.
nlohmann::json QualitySummary(const QualityTotals& totals, std::size_t locations) {
  const double* sums = totals.sums;
  const int n_proposed = totals.n_proposed, n_scaling = totals.n_scaling;
  nlohmann::json summary = {{"locations", locations},
                            {"far_locations", totals.far},
                            {"proposed_ssim_wins_far", totals.proposed_wins_far}};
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
  return summary;
}

// quality.csv and quality.json: the comparison of every location with the actual view.
void WriteQualityTables(const Route& route, const std::vector<LocationViewResult>& results,
                        int window_px, const std::filesystem::path& root) {
  std::ostringstream csv;
  csv << "location,x,y,heading_deg,distance_to_acquisition_m,proposed_psnr_db,proposed_ssim,"
         "proposed_label_agreement,proposed_filled_fraction,scaling_psnr_db,scaling_ssim,"
         "scaling_label_agreement\n";
  nlohmann::json rows = nlohmann::json::array();
  QualityTotals totals;
  for (const LocationViewResult& r : results) rows.push_back(QualityRow(r, csv, totals));
  const nlohmann::json summary = QualitySummary(totals, results.size());
  WriteFileAtomically(root / "quality.csv", csv.str());
  WriteJsonFileAtomically(root / "quality.json", {{"format", "viewseq-view-quality"},
                                                  {"version", 1},
                                                  {"route", route.name},
                                                  {"window_px", window_px},
                                                  {"rows", rows},
                                                  {"summary", summary}});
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
  const LocationRenderer renderer{proposed, scaling, route, options, actual, camera, window_px};
  std::mutex mutex;
  std::size_t done = 0;
  ParallelFor(
      locations.size(),
      [&](std::size_t i) {
        progress.ThrowIfCancelled();
        const std::vector<std::string> warnings =
            RenderLocation(renderer, locations[i], root, result.locations[i]);
        std::lock_guard<std::mutex> lock(mutex);
        for (const std::string& w : warnings) result.warnings.push_back(w);
        ++done;
        progress.Update(double(done) / locations.size(), "generating views");
      },
      options.threads);

  // Location list and, with an actual world, the quality table.
  nlohmann::json index = LocationsToJson(route, options.placement, locations);
  WriteJsonFileAtomically(root / "locations.json", index);
  if (actual) WriteQualityTables(route, result.locations, window_px, root);
  progress.ThrowIfCancelled();
  staging.Commit();
  for (const std::string& w : result.warnings) LogWarning(w);
  return result;
}

}  // namespace viewseq
