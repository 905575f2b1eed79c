#include "engine/pipeline/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/options.h"
#include "engine/core/parallel.h"
#include "engine/core/rng.h"
#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "engine/mapping/visual_odometry.h"
#include "engine/pipeline/experiment_data.h"
#include "engine/pipeline/experiment_outputs.h"
#include "engine/pipeline/experiment_stages.h"
#include "engine/pipeline/study_views.h"
#include "engine/synthesis/scaling_synthesizer.h"
#include "engine/synthesis/view_synthesizer.h"
#include "engine/world/condition.h"
#include "engine/world/simulator.h"

namespace viewseq {

const char* StudyRungName(StudyRung rung) {
  switch (rung) {
    case StudyRung::kActual:
      return "actual";
    case StudyRung::kInformationBound:
      return "information_bound";
    case StudyRung::kPerfectGeometry:
      return "perfect_geometry";
    case StudyRung::kSparseTruePoints:
      return "sparse_true_points";
    case StudyRung::kDenseAtMapPoses:
      return "dense_at_map_poses";
    case StudyRung::kProduct:
      return "product";
    case StudyRung::kScaling:
      return "scaling";
  }
  return "actual";
}

void StudyOptions::Check() const {
  experiment.Check();
  CheckOption(!bands_m.empty() || include_test_route, "bands", "must name at least one route");
  std::set<double> unique;
  for (double b : bands_m) {
    char band[32];
    std::snprintf(band, sizeof(band), "%g", b);
    CheckOption(std::isfinite(b) && b >= 0 && b <= kMaxBandM, "bands",
                std::string("a band of ") + band + " m is outside [0, " +
                    std::to_string(static_cast<int>(kMaxBandM)) +
                    "] m (the campus square's width)");
    CheckOption(unique.insert(b).second, "bands", "a band is given twice");
  }
  CheckOption(seeds >= 1 && seeds <= 50, "seeds", "must be in [1, 50]");
  CheckOption(depth_frame_step >= 1, "depth_frame_step", "must be at least 1");
  CheckOption(depth_width >= 64 && depth_width % 2 == 0, "depth_width", "must be even, >= 64");
  CheckOption(dense_map_frame_step >= 1, "dense_map_frame_step", "must be at least 1");
  CheckOption(dense_map_pixel_step >= 1, "dense_map_pixel_step", "must be at least 1");
  CheckOption(dense_map_max_depth_m > 0, "dense_map_max_depth_m", "must be positive");
  CheckOption(unseen_gray >= 0 && unseen_gray <= 255, "unseen_gray", "must be in [0, 255]");
}

nlohmann::json StudyOptions::ToJson() const {
  return {{"experiment", experiment.ToJson()},
          {"bands_m", bands_m},
          {"include_test_route", include_test_route},
          {"seeds", seeds},
          {"first_seed", first_seed},
          {"depth_frame_step", depth_frame_step},
          {"depth_width", depth_width},
          {"dense_map_frame_step", dense_map_frame_step},
          {"dense_map_pixel_step", dense_map_pixel_step},
          {"dense_map_max_depth_m", dense_map_max_depth_m},
          {"unseen_gray", unseen_gray}};
}

StudyOptions StudyOptions::Quick() {
  StudyOptions o;
  o.experiment = ExperimentOptions::Quick();
  o.seeds = 2;
  o.depth_frame_step = 2;
  o.depth_width = 192;
  o.dense_map_frame_step = 1;
  return o;
}

namespace {

using Clock = std::chrono::steady_clock;

// The acquisition road offset `lateral_m` to its right (towards the square), corners mitred.
std::vector<Eigen::Vector2d> BandRoute(const std::vector<Eigen::Vector2d>& road, double lateral_m) {
  std::vector<Eigen::Vector2d> out;
  auto right_of = [&](std::size_t s) {
    const Eigen::Vector2d d = (road[s + 1] - road[s]).normalized();
    return Eigen::Vector2d(d.y(), -d.x());
  };
  for (std::size_t i = 0; i < road.size(); ++i) {
    Eigen::Vector2d offset;
    if (i == 0) {
      offset = right_of(0);
    } else if (i + 1 == road.size()) {
      offset = right_of(i - 1);
    } else {
      const Eigen::Vector2d a = right_of(i - 1), b = right_of(i);
      offset = (a + b) / (1.0 + a.dot(b));
    }
    out.push_back(road[i] + lateral_m * offset);
  }
  return out;
}

// Recall@k of single views: the true location within one location (route order) of the k
// most likely; and the area under the precision-recall curve of single-view matching (each
// input's best match and its likelihood; a match within one location is right).
void SingleViewFigures(const MethodResult& r, RungFigures* f) {
  const std::size_t n = r.likelihoods.size();
  if (n == 0) return;
  int at1 = 0, at5 = 0;
  std::vector<std::pair<double, bool>> matches;
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double>& l = r.likelihoods[i];
    std::vector<int> order(l.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return l[a] > l[b]; });
    const int truth = r.true_location[i];
    auto near = [&](int j) { return std::abs(j - truth) <= 1; };
    at1 += near(order[0]);
    bool any = false;
    for (std::size_t k = 0; k < std::min<std::size_t>(5, order.size()); ++k) any |= near(order[k]);
    at5 += any;
    matches.push_back({l[order[0]], near(order[0])});
  }
  f->recall_at_1 = 100.0 * at1 / n;
  f->recall_at_5 = 100.0 * at5 / n;
  std::stable_sort(matches.begin(), matches.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  double area = 0, previous_recall = 0;
  int right = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    right += matches[i].second;
    const double precision = static_cast<double>(right) / (i + 1);
    const double recall = static_cast<double>(right) / n;
    area += precision * (recall - previous_recall);
    previous_recall = recall;
  }
  f->pr_auc = area;
}

RungFigures FiguresOf(const MethodResult& r) {
  RungFigures f;
  f.recognition_rate = r.metrics.recognition_rate;
  f.highest_score_rate = r.metrics.highest_score_rate;
  f.highest_score_rate_fold_mean = f.highest_score_rate;
  if (!r.highest_score_rate_over_fold_draws.empty()) {
    double draws = 0;
    for (double rate : r.highest_score_rate_over_fold_draws) draws += rate;
    f.highest_score_rate_fold_mean =
        draws / static_cast<double>(r.highest_score_rate_over_fold_draws.size());
  }
  f.single_view_accuracy = r.single_view_accuracy;
  double sum = 0;
  int count = 0;
  for (double a : r.label_agreement) {
    if (std::isfinite(a)) {
      sum += a;
      ++count;
    }
  }
  f.label_agreement = count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
  for (const LocationResult& l : r.metrics.per_location)
    f.highest_per_location.push_back(l.highest);
  SingleViewFigures(r, &f);
  return f;
}

// Everything a seed shares between its routes.
struct SeedContext {
  const Scene* scene = nullptr;
  const Renderer* renderer = nullptr;
  const Map* map = nullptr;
  std::vector<Rigid3d> truth;
  double camera_height_m = 1.2;  // of the acquisition camera, and so of every route
  const DepthPanoramas* panoramas = nullptr;
  const ViewSynthesizer* product = nullptr;
  const ViewSynthesizer* perfect = nullptr;
  const ViewSynthesizer* sparse_true = nullptr;  // perfect geometry thinned to the map's count
  const ViewSynthesizer* map_poses = nullptr;    // dense points at the map's poses
  const ScalingSynthesizer* scaling = nullptr;
  std::shared_ptr<ObjectRecognizer> recognizer;  // trained on the first route
  ExperimentData recognizer_images;
};

// Locations of a route where a camera can stand for every training view and test input.
std::vector<Location> StandableLocations(const Scene& scene, const Route& route,
                                         const ExperimentOptions& options, int* dropped) {
  std::vector<Location> kept;
  *dropped = 0;
  for (const Location& l : PlaceLocations(route, options.placement)) {
    bool clear = ViewpointIsClear(scene, l.position);
    for (const Rigid3d& pose : TrainingViewpoints(route, l, options.placement)) {
      clear &= ViewpointIsClear(scene, pose.translation.head<2>());
    }
    for (int k = 0; k < options.inputs_per_location; ++k) {
      const double along = (k - 0.5 * (options.inputs_per_location - 1)) * options.input_spacing_m;
      const Rigid3d pose =
          OffsetPose(l, route.camera_height_m, along, options.test_lateral_offset_m, 0);
      clear &= ViewpointIsClear(scene, pose.translation.head<2>());
    }
    if (clear) {
      kept.push_back(l);
    } else {
      ++*dropped;
    }
  }
  return kept;
}

cv::Mat TitledView(const cv::Mat& image, const WindowGrid& grid,
                   const std::vector<WindowRecognition>& windows, const std::string& title) {
  cv::Mat labelled = DrawWindowLabels(image, grid, windows);
  cv::Mat out;
  cv::vconcat(image, labelled, out);
  cv::Mat bar(18, out.cols, CV_8UC3, cv::Scalar::all(255));
  cv::putText(bar, title, cv::Point(3, 13), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::vconcat(bar, out, out);
  return out;
}

// The training viewpoints of every location and the (location, viewpoint) pairs to render.
struct StudyViewJobs {
  std::vector<std::vector<Rigid3d>> viewpoints;
  std::vector<std::pair<int, int>> jobs;
};

// The views of a route by rung: a (actual, product, scaling), b (actual, perfect geometry,
// information bound) and c (actual, sparse true points, dense points at the map's poses).
struct StudyRungViews {
  ExperimentData a, b, c;
};

// Plans the views of the route, sizes every set of `views` to hold them and sets the route's
// mean distance from the acquisition run.
StudyViewJobs PlanStudyViews(const SeedContext& seed, const ExperimentOptions& options,
                             const Route& route, const std::vector<Location>& locations,
                             StudyRoute& out, StudyRungViews& views) {
  const int n = static_cast<int>(locations.size());
  StudyViewJobs plan;
  std::vector<std::vector<Rigid3d>>& viewpoints = plan.viewpoints;
  viewpoints.resize(n);
  std::vector<std::pair<int, int>>& jobs = plan.jobs;
  for (int l = 0; l < n; ++l) {
    viewpoints[l] = TrainingViewpoints(route, locations[l], options.placement);
    for (int v = 0; v < static_cast<int>(viewpoints[l].size()); ++v) jobs.push_back({l, v});
    double best = std::numeric_limits<double>::infinity();
    for (const Rigid3d& t : seed.truth) {
      best = std::min(best, (t.translation.head<2>() - locations[l].position).norm());
    }
    out.mean_distance_m += best / n;
  }
  for (ExperimentData* d : {&views.a, &views.b, &views.c}) {
    for (auto& m : d->views) {
      m.assign(n, {});
      for (int l = 0; l < n; ++l) m[l].resize(viewpoints[l].size());
    }
  }
  return plan;
}

// What rendering the views of a route gives besides the views: the window records of the
// product and perfect-geometry views and the fraction of each view the acquisition saw.
struct StudyViewRecords {
  std::vector<std::vector<WindowRecord>> product, perfect;
  std::vector<double> seen_fraction;
};

// Renders every rung's view of every job into the three sets of `views`.
StudyViewRecords RenderStudyViews(const SeedContext& seed, const ExperimentOptions& options,
                                  const StudyOptions& study, const Camera& camera,
                                  const StudyViewJobs& plan, std::uint64_t stream,
                                  StudyRungViews& views) {
  ExperimentData& a = views.a;
  ExperimentData& b = views.b;
  ExperimentData& c = views.c;
  const std::vector<std::pair<int, int>>& jobs = plan.jobs;
  StudyViewRecords records;
  std::vector<std::vector<WindowRecord>>& product_records = records.product;
  std::vector<std::vector<WindowRecord>>& perfect_records = records.perfect;
  product_records.resize(jobs.size());
  perfect_records.resize(jobs.size());
  std::vector<double>& seen_fraction = records.seen_fraction;
  seen_fraction.assign(jobs.size(), 0);
  const Condition condition = ConditionPreset("acquisition");
  ParallelFor(jobs.size(), [&](std::size_t j) {
    const auto [l, v] = jobs[j];
    const Rigid3d& pose = plan.viewpoints[l][v];
    RenderOptions r;
    r.threads = 1;
    r.noise_seed = HashMix(options.seed, HashMix(stream, j));
    const RenderResult actual = seed.renderer->Render(camera, pose, condition, r);
    a.views[0][l][v] = b.views[0][l][v] = c.views[0][l][v] = {actual.color, actual.labels};
    const cv::Mat seen = SeenMask(*seed.panoramas, camera, pose, actual.depth);
    seen_fraction[j] = cv::countNonZero(seen) / static_cast<double>(seen.total());
    LabelledImage bound{actual.color.clone(), actual.labels.clone()};
    ApplySeenMask(seen, study.unseen_gray, &bound.image, &bound.labels);
    b.views[2][l][v] = bound;
    GeneratedView p = seed.product->Generate(pose, camera);
    a.views[1][l][v] = {p.image, p.labels};
    product_records[j] = std::move(p.windows);
    GeneratedView g = seed.perfect->Generate(pose, camera);
    b.views[1][l][v] = {g.image, g.labels};
    perfect_records[j] = std::move(g.windows);
    GeneratedView s = seed.scaling->Generate(pose, camera);
    a.views[2][l][v] = {s.image, s.labels};
    GeneratedView t = seed.sparse_true->Generate(pose, camera);
    c.views[1][l][v] = {t.image, t.labels};
    GeneratedView m = seed.map_poses->Generate(pose, camera);
    c.views[2][l][v] = {m.image, m.labels};
  });
  return records;
}

// The evaluation of each set of a route's views.
struct StudyRungReports {
  ExperimentReport a, b, c;
};

// Trains (on the seed's first route) or reuses the recogniser, evaluates a, b and c and
// stores every rung's figures.
void EvaluateRungs(SeedContext& seed, const ExperimentOptions& options,
                   const std::vector<Location>& locations, const Progress& progress,
                   StudyRungViews& views, StudyRungReports& reports, StudyRoute& out) {
  ExperimentData& a = views.a;
  ExperimentData& b = views.b;
  ExperimentData& c = views.c;
  ExperimentReport& ra = reports.a;
  ExperimentReport& rb = reports.b;
  ExperimentReport& rc = reports.c;
  if (seed.recognizer) {
    a.given_recognizer = seed.recognizer;
  } else {
    a.recognizer_train = seed.recognizer_images.recognizer_train;
    a.recognizer_test = seed.recognizer_images.recognizer_test;
  }
  ra.locations = rb.locations = rc.locations = locations;
  auto no_stage = [](const std::string&) {};
  RunLearningAndEvaluation(a, options, ra, progress.Sub(0.5, 0.67), no_stage);
  seed.recognizer = ra.recognizer;
  b.given_recognizer = c.given_recognizer = seed.recognizer;
  RunLearningAndEvaluation(b, options, rb, progress.Sub(0.67, 0.83), no_stage);
  RunLearningAndEvaluation(c, options, rc, progress.Sub(0.83, 1.0), no_stage);
  out.rungs[static_cast<int>(StudyRung::kActual)] = FiguresOf(ra.methods[0]);
  out.rungs[static_cast<int>(StudyRung::kProduct)] = FiguresOf(ra.methods[1]);
  out.rungs[static_cast<int>(StudyRung::kScaling)] = FiguresOf(ra.methods[2]);
  out.rungs[static_cast<int>(StudyRung::kPerfectGeometry)] = FiguresOf(rb.methods[1]);
  out.rungs[static_cast<int>(StudyRung::kInformationBound)] = FiguresOf(rb.methods[2]);
  out.rungs[static_cast<int>(StudyRung::kSparseTruePoints)] = FiguresOf(rc.methods[1]);
  out.rungs[static_cast<int>(StudyRung::kDenseAtMapPoses)] = FiguresOf(rc.methods[2]);
}

// The middle view of the middle location, every rung with its recognised labels.
void DrawRouteStrip(const std::string& band, const std::vector<Location>& locations,
                    const StudyViewJobs& plan, const StudyRungViews& views,
                    const StudyRungReports& reports, cv::Mat* strip) {
  const ExperimentData& a = views.a;
  const ExperimentData& b = views.b;
  const ExperimentData& c = views.c;
  const ExperimentReport& ra = reports.a;
  const ExperimentReport& rb = reports.b;
  const ExperimentReport& rc = reports.c;
  const int n = static_cast<int>(locations.size());
  const int l = n / 2;
  const int v = static_cast<int>(plan.viewpoints[l].size()) / 2;
  const WindowGrid& grid = ra.grid;
  std::vector<cv::Mat> columns = {
      TitledView(a.views[0][l][v].image, grid, ra.methods[0].view_windows[l][v], "actual"),
      TitledView(b.views[2][l][v].image, grid, rb.methods[2].view_windows[l][v],
                 "information bound"),
      TitledView(b.views[1][l][v].image, grid, rb.methods[1].view_windows[l][v],
                 "perfect geometry"),
      TitledView(c.views[1][l][v].image, grid, rc.methods[1].view_windows[l][v],
                 "sparse true points"),
      TitledView(c.views[2][l][v].image, grid, rc.methods[2].view_windows[l][v],
                 "dense at map poses"),
      TitledView(a.views[1][l][v].image, grid, ra.methods[1].view_windows[l][v], "product"),
      TitledView(a.views[2][l][v].image, grid, ra.methods[2].view_windows[l][v], "scaling")};
  cv::hconcat(columns, *strip);
  cv::Mat bar(20, strip->cols, CV_8UC3, cv::Scalar::all(235));
  cv::putText(bar, "band " + band + " m, location " + locations[l].id, cv::Point(4, 14),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::vconcat(bar, *strip, *strip);
}

StudyRoute EvaluateStudyRoute(SeedContext& seed, const ExperimentOptions& options,
                              const std::string& band, double lateral_m,
                              const std::vector<Eigen::Vector2d>& vertices, std::uint64_t stream,
                              const StudyOptions& study, cv::Mat* strip, const Progress& progress) {
  StudyRoute out;
  out.band = band;
  out.lateral_m = lateral_m;
  Route route;
  route.name = "band-" + band;
  route.vertices = vertices;
  route.camera_height_m = seed.camera_height_m;
  const std::vector<Location> locations =
      StandableLocations(*seed.scene, route, options, &out.dropped_locations);
  out.locations = static_cast<int>(locations.size());
  if (locations.size() < 2) {
    throw ComputationError("route " + route.name + " has fewer than two standable locations");
  }
  for (const Location& l : locations) out.location_ids.push_back(l.id);
  const Camera camera =
      Camera::PinholeFromHfov(options.view_width, options.view_height, options.view_hfov_deg);
  StudyRungViews views;
  ExperimentData& a = views.a;
  ExperimentData& b = views.b;
  a.camera = b.camera = views.c.camera = camera;
  const StudyViewJobs plan = PlanStudyViews(seed, options, route, locations, out, views);
  const std::vector<std::pair<int, int>>& jobs = plan.jobs;
  const StudyViewRecords records =
      RenderStudyViews(seed, options, study, camera, plan, stream, views);
  const std::vector<double>& seen_fraction = records.seen_fraction;
  out.seen_fraction = std::accumulate(seen_fraction.begin(), seen_fraction.end(), 0.0) /
                      static_cast<double>(seen_fraction.size());
  progress.Update(0.4, "route " + band + ": views");
  RenderTestTraversal(*seed.renderer, locations, route.camera_height_m, options, stream, a);
  for (ExperimentData* d : {&b, &views.c}) {
    d->test_inputs = a.test_inputs;
    d->test_labels = a.test_labels;
    d->test_true_location = a.test_true_location;
  }
  StudyRungReports reports;
  EvaluateRungs(seed, options, locations, progress, views, reports, out);
  out.product_windows =
      DiagnoseGeneratedViews(jobs, records.product, a, 1, camera, locations, options.window_px);
  out.perfect_windows =
      DiagnoseGeneratedViews(jobs, records.perfect, b, 1, camera, locations, options.window_px);
  out.product_windows.erase("per_location");
  out.perfect_windows.erase("per_location");
  if (strip) DrawRouteStrip(band, locations, plan, views, reports, strip);
  return out;
}

// The routes a seed evaluates (named by their band, or "test") and their lateral offsets from
// the acquisition road (NaN for the test route).
struct StudyRouteList {
  std::vector<std::pair<std::string, std::vector<Eigen::Vector2d>>> routes;
  std::vector<double> laterals;
};

StudyRouteList StudyRoutes(const StudyOptions& study, const Scene& scene,
                           const std::vector<Eigen::Vector2d>& road) {
  StudyRouteList list;
  std::vector<std::pair<std::string, std::vector<Eigen::Vector2d>>>& routes = list.routes;
  std::vector<double>& laterals = list.laterals;
  for (double b : study.bands_m) {
    char name[32];
    std::snprintf(name, sizeof(name), "%g", b);
    routes.push_back({name, BandRoute(road, b)});
    laterals.push_back(b);
  }
  if (study.include_test_route) {
    routes.push_back({"test", SceneRoute(scene, "test")});
    laterals.push_back(std::numeric_limits<double>::quiet_NaN());
  }
  return list;
}

StudySeed RunStudySeed(const StudyOptions& study, std::uint64_t seed_value,
                       const std::filesystem::path& work_dir,
                       std::vector<std::pair<std::string, cv::Mat>>* strips,
                       const Progress& progress) {
  const Clock::time_point start = Clock::now();
  ExperimentOptions options = study.experiment;
  options.seed = seed_value;
  StudySeed out;
  out.seed = seed_value;
  const Scene scene = BuildCampusScene(seed_value);
  const Renderer renderer(scene);
  const std::vector<Eigen::Vector2d> road = SceneRoute(scene, "acquisition");
  SimulationOptions sim;
  sim.camera = Camera::Equirectangular(options.acquisition_width, options.acquisition_height);
  sim.drive.spacing_m = options.acquisition_spacing_m;
  sim.max_frames = options.acquisition_frames;
  sim.write_depth = false;
  sim.seed = seed_value;
  sim.odometry.seed = seed_value;
  const std::filesystem::path dataset_dir = work_dir / "dataset";
  SimulationResult simulation = SimulateAcquisition(scene, road, ConditionPreset("acquisition"),
                                                    sim, dataset_dir, progress.Sub(0.0, 0.25));
  const Dataset dataset = ReadDataset(dataset_dir);
  MappingReport mapping_report;
  Map map =
      BuildMapFromSequence(dataset, options.mapping, progress.Sub(0.25, 0.35), &mapping_report);
  out.map_points = static_cast<int>(map.points.size());
  SeedContext context;
  context.scene = &scene;
  context.renderer = &renderer;
  context.map = &map;
  for (const VehiclePose& v : simulation.truth) context.truth.push_back(v.world_from_cam);
  context.camera_height_m = sim.drive.camera_height_m;
  progress.Update(0.35, "depth panoramas");
  const DepthPanoramas panoramas =
      RenderDepthPanoramas(renderer, context.truth, study.depth_frame_step, study.depth_width);
  context.panoramas = &panoramas;
  auto dense_map = [&](DenseMapPoses poses) {
    return DenseDepthMap(map.keyframes, context.truth, panoramas, poses, study.dense_map_frame_step,
                         study.dense_map_pixel_step, study.dense_map_max_depth_m);
  };
  const Map dense = dense_map(DenseMapPoses::kTrue);
  const Map dense_at_map_poses = dense_map(DenseMapPoses::kMap);
  const Map sparse_true = ThinnedMap(dense, map.points.size(), HashMix(seed_value, 0x5ba75e));
  out.dense_map_points = static_cast<int>(dense.points.size());
  const Camera camera =
      Camera::PinholeFromHfov(options.view_width, options.view_height, options.view_hfov_deg);
  const auto images = KeyframeImagesForMap(map, &dataset);
  images->LoadAll();
  const ViewSynthesizer product(map, images, ExperimentSynthesisOptions(options, camera));
  const ViewSynthesizer perfect(dense, images, ExperimentSynthesisOptions(options, camera));
  const ViewSynthesizer sparse_true_synthesizer(sparse_true, images,
                                                ExperimentSynthesisOptions(options, camera));
  const ViewSynthesizer map_poses_synthesizer(dense_at_map_poses, images,
                                              ExperimentSynthesisOptions(options, camera));
  const ScalingSynthesizer scaling(map, images, ExperimentScalingOptions(options, camera));
  context.product = &product;
  context.perfect = &perfect;
  context.sparse_true = &sparse_true_synthesizer;
  context.map_poses = &map_poses_synthesizer;
  context.scaling = &scaling;
  context.recognizer_images.camera = camera;
  RenderRecognizerImages(renderer, simulation.truth, {SceneRoute(scene, "test")},
                         sim.drive.camera_height_m, options, context.recognizer_images);
  simulation = {};

  const StudyRouteList list = StudyRoutes(study, scene, road);
  const std::vector<std::pair<std::string, std::vector<Eigen::Vector2d>>>& routes = list.routes;
  const std::vector<double>& laterals = list.laterals;
  for (std::size_t r = 0; r < routes.size(); ++r) {
    const double begin = 0.4 + 0.6 * r / routes.size();
    const double end = 0.4 + 0.6 * (r + 1) / routes.size();
    cv::Mat strip;
    out.routes.push_back(EvaluateStudyRoute(context, options, routes[r].first, laterals[r],
                                            routes[r].second, r + 1, study,
                                            strips ? &strip : nullptr, progress.Sub(begin, end)));
    if (strips) strips->push_back({routes[r].first, strip});
  }
  std::filesystem::remove_all(dataset_dir);
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  LogInfo("study: seed " + std::to_string(seed_value) + " took " + std::to_string(out.seconds) +
          " s");
  return out;
}

}  // namespace

StudyReport RunStudy(const StudyOptions& options, const std::filesystem::path& out_dir,
                     const Progress& progress) {
  options.Check();
  const Clock::time_point start = Clock::now();
  StudyReport report;
  report.options = options;
  AtomicDirectory out(out_dir);
  std::vector<std::pair<std::string, cv::Mat>> strips;
  for (int s = 0; s < options.seeds; ++s) {
    const std::uint64_t seed = options.first_seed + static_cast<std::uint64_t>(s);
    const Progress sub = progress.Sub(static_cast<double>(s) / options.seeds,
                                      static_cast<double>(s + 1) / options.seeds);
    try {
      report.seeds.push_back(
          RunStudySeed(options, seed, out.staging() / "work", s == 0 ? &strips : nullptr, sub));
    } catch (const CancelledError&) {
      throw;
    } catch (const std::exception& e) {
      throw ComputationError("study: seed " + std::to_string(seed) + " failed: " + e.what());
    }
  }
  std::filesystem::remove_all(out.staging() / "work");
  report.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  report.complete = true;
  for (const auto& [band, strip] : strips) {
    if (strip.empty()) continue;
    // A named reference: clang 14 (the fuzz preset) cannot capture a structured binding.
    const cv::Mat& image = strip;
    WriteAtomicallyWith(out.staging() / ("strip_" + band + ".png"),
                        [&](const std::filesystem::path& p) { cv::imwrite(p.string(), image); });
  }
  for (const char* figure : {"highest_score_rate", "recognition_rate", "recall_at_1"}) {
    const cv::Mat curve = DrawStudyCurve(report, figure);
    WriteAtomicallyWith(out.staging() / (std::string("curve_") + figure + ".png"),
                        [&](const std::filesystem::path& p) { cv::imwrite(p.string(), curve); });
  }
  const cv::Mat seen = DrawSeenFraction(report);
  WriteAtomicallyWith(out.staging() / "seen_fraction.png",
                      [&](const std::filesystem::path& p) { cv::imwrite(p.string(), seen); });
  WriteFileAtomically(out.staging() / "report.md", report.ToMarkdown());
  WriteFileAtomically(out.staging() / "report.json", report.ToJson().dump(1));
  out.Commit();
  return report;
}

}  // namespace viewseq
