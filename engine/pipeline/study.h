#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/core/progress.h"
#include "engine/pipeline/experiment.h"

namespace viewseq {

// The rungs of the study's ladder (docs/modules/study.md): what each view sequence can know.
enum class StudyRung {
  kActual = 0,            // rendered at the viewpoint
  kInformationBound = 1,  // the actual view, grey where no acquisition frame saw the surface
  kPerfectGeometry = 2,   // the synthesis on a dense map from rendered depth and true poses
  // Perfect geometry with its points thinned at random to the visual-odometry map's count:
  // what the map's sparsity alone costs.
  kSparseTruePoints = 3,
  // The dense rendered-depth points lifted at the visual-odometry poses, keyframes there too:
  // what the poses alone cost.
  kDenseAtMapPoses = 4,
  kProduct = 5,  // the synthesis on the visual-odometry map
  kScaling = 6,  // the scaling baseline (visual-odometry map)
};
constexpr int kStudyRungCount = 7;
const char* StudyRungName(StudyRung rung);

// Options of the distance study: test routes at controlled lateral distances from the
// acquisition road, each evaluated as the paper's experiment, over several seeds.
struct StudyOptions {
  // Sizes, recogniser, location SVMs, filter, test traversal and synthesis: as the
  // experiment (its seed is replaced by each study seed).
  ExperimentOptions experiment;
  // Lateral distances of the band routes from the acquisition road, metres, towards the
  // square (0 = on the road, as the paper's location A).
  std::vector<double> bands_m = {0, 3, 6, 10, 20, 30};
  bool include_test_route = true;  // also the campus test route (band "test")
  int seeds = 5;
  std::uint64_t first_seed = 1;
  // The acquisition frames' depth panoramas that decide what the acquisition saw (the
  // information bound) and give the perfect-geometry map: every `depth_frame_step`-th frame,
  // `depth_width` x depth_width/2 pixels; the dense map takes every
  // `dense_map_frame_step`-th of those and every `dense_map_pixel_step`-th pixel.
  int depth_frame_step = 2;
  int depth_width = 256;
  int dense_map_frame_step = 2;
  int dense_map_pixel_step = 2;
  double dense_map_max_depth_m = 150;
  // Grey level of the information bound's unseen pixels.
  int unseen_gray = 128;

  // The farthest band the campus allows (the square's width).
  static constexpr double kMaxBandM = 30.0;
  // Throws OptionsError naming the field.
  void Check() const;
  nlohmann::json ToJson() const;
  // Quick preset: the experiment's quick sizes, two seeds, coarser depth panoramas.
  static StudyOptions Quick();
};

// Figures of one rung on one route of one seed.
struct RungFigures {
  double recognition_rate = 0;
  double highest_score_rate = 0;
  // The mean over the draws of the location SVMs' probability folds (the experiment's
  // highest_score_rate_over_fold_draws; highest_score_rate when there are none).
  double highest_score_rate_fold_mean = 0;
  double single_view_accuracy = 0;
  double recall_at_1 = 0;  // single view, true location within one location of the top k
  double recall_at_5 = 0;
  double pr_auc = 0;           // area under the precision-recall curve of single-view matching
  double label_agreement = 0;  // mean window-label agreement with the actual views
  std::vector<int> highest_per_location;  // inputs with the highest score, per location
};

// One route of one seed.
struct StudyRoute {
  std::string band;  // "0", "3", ..., or "test"
  double lateral_m = 0;
  int locations = 0;
  int dropped_locations = 0;   // placed where a camera cannot stand (trunk, wall)
  double mean_distance_m = 0;  // of the locations from the acquisition trajectory
  double seen_fraction = 0;    // of the actual views' pixels some acquisition frame saw
  std::array<RungFigures, kStudyRungCount> rungs;
  // Window-label agreement of the product's and the perfect-geometry views with the actual
  // views, by windows with / without map points and above / below the horizon.
  nlohmann::json product_windows;
  nlohmann::json perfect_windows;
  std::vector<std::string> location_ids;
};

struct StudySeed {
  std::uint64_t seed = 0;
  int map_points = 0;
  int dense_map_points = 0;
  std::vector<StudyRoute> routes;
  double seconds = 0;
};

// Mean over seeds with the half-width of its 95 % Student-t interval (0 for one seed).
struct MeanInterval {
  double mean = 0;
  double half_width = 0;
  int count = 0;
};
MeanInterval MeanWithInterval(const std::vector<double>& values);

struct StudyReport {
  bool complete = false;
  StudyOptions options;
  std::vector<StudySeed> seeds;
  double total_seconds = 0;

  // The bands in order (as in the first seed).
  std::vector<std::string> Bands() const;
  // A figure of one rung at one band over the seeds; `figure` is a RungFigures field name
  // ("highest_score_rate", ...).
  MeanInterval Figure(const std::string& band, StudyRung rung, const std::string& figure) const;
  MeanInterval SeenFraction(const std::string& band) const;
  nlohmann::json ToJson() const;
  std::string ToMarkdown() const;
};

// Runs the study: per seed one campus, acquisition, visual-odometry map, dense map and
// recogniser; per route its locations, five views per location and rung, the test traversal
// and the location SVMs of every rung. Writes report.json, report.md and the plots into
// `out_dir` at the end (staged, so a failed or cancelled study leaves no report that looks
// complete). Throws OptionsError before anything runs, ComputationError naming the seed that
// failed, CancelledError.
StudyReport RunStudy(const StudyOptions& options, const std::filesystem::path& out_dir,
                     const Progress& progress);

// The plots: highest-score rate against distance per rung with intervals, the seen fraction
// against distance.
cv::Mat DrawStudyCurve(const StudyReport& report, const std::string& figure);
cv::Mat DrawSeenFraction(const StudyReport& report);

}  // namespace viewseq
