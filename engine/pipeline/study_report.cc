// The study's report: means over seeds with intervals, JSON, Markdown and plots.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/pipeline/study.h"

namespace viewseq {
namespace {

// Two-sided 95 % quantiles of Student's t for 1..30 degrees of freedom.
constexpr std::array<double, 30> kT975 = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                          2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                          2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                          2.060,  2.056, 2.052, 2.048, 2.045, 2.042};

double FieldOf(const RungFigures& f, const std::string& figure) {
  if (figure == "recognition_rate") return f.recognition_rate;
  if (figure == "highest_score_rate") return f.highest_score_rate;
  if (figure == "highest_score_rate_fold_mean") return f.highest_score_rate_fold_mean;
  if (figure == "single_view_accuracy") return f.single_view_accuracy;
  if (figure == "recall_at_1") return f.recall_at_1;
  if (figure == "recall_at_5") return f.recall_at_5;
  if (figure == "pr_auc") return f.pr_auc;
  if (figure == "label_agreement") return f.label_agreement;
  throw InputError("unknown study figure '" + figure + "'");
}

std::string Fixed(double v, int digits = 1) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

std::string WithInterval(const MeanInterval& m, int digits = 1) {
  if (m.count == 0) return "n/a";
  return Fixed(m.mean, digits) + " ± " + Fixed(m.half_width, digits);
}

nlohmann::json FiguresToJson(const RungFigures& f) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"recognition_rate", f.recognition_rate},
          {"highest_score_rate", f.highest_score_rate},
          {"highest_score_rate_fold_mean", f.highest_score_rate_fold_mean},
          {"single_view_accuracy", f.single_view_accuracy},
          {"recall_at_1", f.recall_at_1},
          {"recall_at_5", f.recall_at_5},
          {"pr_auc", f.pr_auc},
          {"label_agreement", number(f.label_agreement)},
          {"highest_per_location", f.highest_per_location}};
}

const std::array<cv::Scalar, kStudyRungCount> kRungColours = {
    cv::Scalar(40, 40, 40),   cv::Scalar(160, 160, 160), cv::Scalar(200, 120, 0),
    cv::Scalar(220, 80, 200), cv::Scalar(0, 170, 230),   cv::Scalar(30, 30, 220),
    cv::Scalar(0, 160, 60)};

// A plot frame: axes from x 0..x_max m and y 0..y_max, returns the pixel of a value.
struct PlotFrame {
  cv::Mat image{420, 640, CV_8UC3, cv::Scalar::all(255)};
  int left = 60, right = 170, top = 30, bottom = 50;
  double x_max = 30, y_max = 100;
  cv::Point At(double x, double y) const {
    const double w = image.cols - left - right, h = image.rows - top - bottom;
    return cv::Point(static_cast<int>(left + w * x / x_max),
                     static_cast<int>(image.rows - bottom - h * y / y_max));
  }
  void Axes(const std::string& title, const std::string& y_label, double y_step) {
    cv::line(image, At(0, 0), At(x_max, 0), cv::Scalar::all(0), 1);
    cv::line(image, At(0, 0), At(0, y_max), cv::Scalar::all(0), 1);
    for (double y = 0; y <= y_max + 1e-9; y += y_step) {
      cv::line(image, At(0, y), At(x_max, y), cv::Scalar::all(225), 1);
      cv::putText(image, Fixed(y, y_step < 1 ? 1 : 0), At(0, y) + cv::Point(-40, 4),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar::all(0), 1, cv::LINE_AA);
    }
    for (double x = 0; x <= x_max + 1e-9; x += 5) {
      cv::putText(image, Fixed(x, 0), At(x, 0) + cv::Point(-6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                  cv::Scalar::all(0), 1, cv::LINE_AA);
    }
    cv::putText(image, "distance from the acquisition road (m)",
                cv::Point(left + 60, image.rows - 10), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar::all(0), 1, cv::LINE_AA);
    cv::putText(image, title, cv::Point(left, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar::all(0), 1, cv::LINE_AA);
    cv::putText(image, y_label, cv::Point(4, top - 8), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  void Series(const std::vector<std::pair<double, MeanInterval>>& points, const cv::Scalar& colour,
              int offset_px) {
    cv::Point previous(-1, -1);
    for (const auto& [x, m] : points) {
      const cv::Point p = At(x, m.mean) + cv::Point(offset_px, 0);
      const cv::Point lo = At(x, std::max(0.0, m.mean - m.half_width)) + cv::Point(offset_px, 0);
      const cv::Point hi = At(x, std::min(y_max, m.mean + m.half_width)) + cv::Point(offset_px, 0);
      cv::line(image, lo, hi, colour, 1, cv::LINE_AA);
      cv::circle(image, p, 3, colour, cv::FILLED, cv::LINE_AA);
      if (previous.x >= 0) cv::line(image, previous, p, colour, 2, cv::LINE_AA);
      previous = p;
    }
  }
  void Legend(int row, const std::string& text, const cv::Scalar& colour) {
    const cv::Point at(image.cols - right + 12, top + 10 + 20 * row);
    cv::line(image, at, at + cv::Point(20, 0), colour, 2, cv::LINE_AA);
    cv::putText(image, text, at + cv::Point(26, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar::all(0), 1, cv::LINE_AA);
  }
};

}  // namespace

MeanInterval MeanWithInterval(const std::vector<double>& values) {
  MeanInterval m;
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  m.count = static_cast<int>(finite.size());
  if (finite.empty()) return m;
  for (double v : finite) m.mean += v / finite.size();
  if (finite.size() < 2) return m;
  double ss = 0;
  for (double v : finite) ss += (v - m.mean) * (v - m.mean);
  const double sd = std::sqrt(ss / (finite.size() - 1));
  const std::size_t df = finite.size() - 1;
  const double t = df <= kT975.size() ? kT975[df - 1] : 1.96;
  m.half_width = t * sd / std::sqrt(static_cast<double>(finite.size()));
  return m;
}

std::vector<std::string> StudyReport::Bands() const {
  std::vector<std::string> bands;
  if (!seeds.empty()) {
    for (const StudyRoute& r : seeds.front().routes) bands.push_back(r.band);
  }
  return bands;
}

MeanInterval StudyReport::Figure(const std::string& band, StudyRung rung,
                                 const std::string& figure) const {
  std::vector<double> values;
  for (const StudySeed& s : seeds) {
    for (const StudyRoute& r : s.routes) {
      if (r.band == band) values.push_back(FieldOf(r.rungs[static_cast<int>(rung)], figure));
    }
  }
  return MeanWithInterval(values);
}

MeanInterval StudyReport::SeenFraction(const std::string& band) const {
  std::vector<double> values;
  for (const StudySeed& s : seeds) {
    for (const StudyRoute& r : s.routes) {
      if (r.band == band) values.push_back(r.seen_fraction);
    }
  }
  return MeanWithInterval(values);
}

nlohmann::json StudyReport::ToJson() const {
  nlohmann::json j;
  j["format"] = "viewseq-study-report";
  j["version"] = 1;
  j["complete"] = complete;
  j["options"] = options.ToJson();
  j["interval"] = "95 % Student-t interval of the mean over seeds (half-width)";
  j["total_seconds"] = total_seconds;
  nlohmann::json seeds_json = nlohmann::json::array();
  for (const StudySeed& s : seeds) {
    nlohmann::json routes = nlohmann::json::array();
    for (const StudyRoute& r : s.routes) {
      nlohmann::json rungs = nlohmann::json::object();
      for (int k = 0; k < kStudyRungCount; ++k) {
        rungs[StudyRungName(static_cast<StudyRung>(k))] = FiguresToJson(r.rungs[k]);
      }
      routes.push_back({{"band", r.band},
                        {"lateral_m", std::isfinite(r.lateral_m) ? nlohmann::json(r.lateral_m)
                                                                 : nlohmann::json()},
                        {"locations", r.locations},
                        {"location_ids", r.location_ids},
                        {"dropped_locations", r.dropped_locations},
                        {"mean_distance_m", r.mean_distance_m},
                        {"seen_fraction", r.seen_fraction},
                        {"rungs", rungs},
                        {"product_windows", r.product_windows},
                        {"perfect_geometry_windows", r.perfect_windows}});
    }
    seeds_json.push_back({{"seed", s.seed},
                          {"map_points", s.map_points},
                          {"dense_map_points", s.dense_map_points},
                          {"seconds", s.seconds},
                          {"routes", routes}});
  }
  j["seeds"] = seeds_json;
  nlohmann::json summary = nlohmann::json::array();
  for (const std::string& band : Bands()) {
    nlohmann::json b = {{"band", band}};
    const MeanInterval seen = SeenFraction(band);
    b["seen_fraction"] = {seen.mean, seen.half_width};
    for (int k = 0; k < kStudyRungCount; ++k) {
      nlohmann::json rung = nlohmann::json::object();
      for (const char* figure :
           {"recognition_rate", "highest_score_rate", "highest_score_rate_fold_mean",
            "single_view_accuracy", "recall_at_1", "recall_at_5", "pr_auc", "label_agreement"}) {
        const MeanInterval m = Figure(band, static_cast<StudyRung>(k), figure);
        rung[figure] = {m.mean, m.half_width};
      }
      b[StudyRungName(static_cast<StudyRung>(k))] = rung;
    }
    summary.push_back(b);
  }
  j["summary_mean_and_half_width"] = summary;
  return j;
}

std::string StudyReport::ToMarkdown() const {
  std::ostringstream md;
  md << "# Distance study\n\n";
  md << (complete ? "" : "**Incomplete.**\n\n");
  md << seeds.size() << " seeds (" << options.first_seed << ".."
     << options.first_seed + seeds.size() - 1 << "), " << total_seconds
     << " s. Every figure is the mean over the seeds ± the half-width of its 95 % Student-t "
        "interval.\n\n";
  const char* kRungTitles[kStudyRungCount] = {"actual",
                                              "information bound",
                                              "perfect geometry",
                                              "sparse true points",
                                              "dense at map poses",
                                              "product (VO map)",
                                              "scaling"};
  auto table = [&](const std::string& figure, const std::string& title, int digits) {
    md << "## " << title << "\n\n| band (m) | seen fraction |";
    for (const char* t : kRungTitles) md << " " << t << " |";
    md << "\n|---|---|";
    for (int k = 0; k < kStudyRungCount; ++k) md << "---|";
    md << "\n";
    for (const std::string& band : Bands()) {
      md << "| " << band << " | " << WithInterval(SeenFraction(band), 3) << " |";
      for (int k = 0; k < kStudyRungCount; ++k) {
        md << " " << WithInterval(Figure(band, static_cast<StudyRung>(k), figure), digits) << " |";
      }
      md << "\n";
    }
    md << "\n";
  };
  table("highest_score_rate", "Highest-score rate (%)", 1);
  table("highest_score_rate_fold_mean",
        "Highest-score rate, mean over five draws of the location SVMs' folds (%)", 1);
  table("recognition_rate", "Recognition rate (%)", 1);
  table("single_view_accuracy", "Single-view accuracy (%)", 1);
  table("recall_at_1", "Recall@1, one location tolerance (%)", 1);
  table("recall_at_5", "Recall@5, one location tolerance (%)", 1);
  table("pr_auc", "Area under the precision-recall curve, single views", 3);
  table("label_agreement", "Window-label agreement with the actual views", 3);
  md << "## Where the highest-score gap goes\n\n"
        "Points of highest-score rate lost between rungs: information (actual to information "
        "bound), method (information bound to perfect geometry), map (perfect geometry to "
        "product); of the map, what its sparsity alone costs (perfect geometry to sparse true "
        "points) and what its poses alone cost (perfect geometry to dense at map poses).\n\n"
        "| band (m) | actual - product | information | method | map | of it: sparsity | of it: "
        "poses |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& band : Bands()) {
    auto rate = [&](StudyRung r) { return Figure(band, r, "highest_score_rate").mean; };
    md << "| " << band << " | " << Fixed(rate(StudyRung::kActual) - rate(StudyRung::kProduct))
       << " | " << Fixed(rate(StudyRung::kActual) - rate(StudyRung::kInformationBound)) << " | "
       << Fixed(rate(StudyRung::kInformationBound) - rate(StudyRung::kPerfectGeometry)) << " | "
       << Fixed(rate(StudyRung::kPerfectGeometry) - rate(StudyRung::kProduct)) << " | "
       << Fixed(rate(StudyRung::kPerfectGeometry) - rate(StudyRung::kSparseTruePoints)) << " | "
       << Fixed(rate(StudyRung::kPerfectGeometry) - rate(StudyRung::kDenseAtMapPoses)) << " |\n";
  }
  md << "\n## Product windows against the actual views (seed means of label agreement)\n\n"
        "| band (m) | points, above | points, below | no points, above | no points, below |\n"
        "|---|---|---|---|---|\n";
  for (const std::string& band : Bands()) {
    md << "| " << band << " |";
    for (const char* part : {"points_above_horizon", "points_below_horizon", "empty_above_horizon",
                             "empty_below_horizon"}) {
      std::vector<double> values;
      for (const StudySeed& s : seeds) {
        for (const StudyRoute& r : s.routes) {
          if (r.band == band && r.product_windows.contains(part) &&
              r.product_windows[part]["windows"].get<int>() > 0) {
            values.push_back(r.product_windows[part]["label_agreement"].get<double>());
          }
        }
      }
      md << " " << WithInterval(MeanWithInterval(values), 3) << " |";
    }
    md << "\n";
  }
  md << "\n## Seeds\n\n| seed | map points | dense map points | seconds | locations per route |\n"
        "|---|---|---|---|---|\n";
  for (const StudySeed& s : seeds) {
    md << "| " << s.seed << " | " << s.map_points << " | " << s.dense_map_points << " | "
       << Fixed(s.seconds, 0) << " |";
    for (const StudyRoute& r : s.routes) {
      md << " " << r.band << ": " << r.locations;
      if (r.dropped_locations > 0) md << " (" << r.dropped_locations << " dropped)";
    }
    md << " |\n";
  }
  return md.str();
}

cv::Mat DrawStudyCurve(const StudyReport& report, const std::string& figure) {
  PlotFrame plot;
  double x_max = 5;
  for (const std::string& band : report.Bands()) {
    if (band != "test") x_max = std::max(x_max, std::stod(band));
  }
  plot.x_max = std::ceil(x_max / 5) * 5;
  plot.Axes(figure + " against distance (mean, 95 % interval)", "%", 20);
  const char* kNames[kStudyRungCount] = {"actual",    "info bound", "perfect geom.", "sparse true",
                                         "map poses", "product",    "scaling"};
  for (int k = 0; k < kStudyRungCount; ++k) {
    std::vector<std::pair<double, MeanInterval>> points;
    for (const std::string& band : report.Bands()) {
      if (band == "test") continue;
      points.push_back({std::stod(band), report.Figure(band, static_cast<StudyRung>(k), figure)});
    }
    plot.Series(points, kRungColours[k], 2 * k - kStudyRungCount + 1);
    plot.Legend(k, kNames[k], kRungColours[k]);
  }
  return plot.image;
}

cv::Mat DrawSeenFraction(const StudyReport& report) {
  PlotFrame plot;
  plot.y_max = 1.0;
  double x_max = 5;
  for (const std::string& band : report.Bands()) {
    if (band != "test") x_max = std::max(x_max, std::stod(band));
  }
  plot.x_max = std::ceil(x_max / 5) * 5;
  plot.Axes("seen fraction of the actual views (mean, 95 % interval)", "fraction", 0.2);
  std::vector<std::pair<double, MeanInterval>> points;
  for (const std::string& band : report.Bands()) {
    if (band != "test") points.push_back({std::stod(band), report.SeenFraction(band)});
  }
  plot.Series(points, kRungColours[1], 0);
  plot.Legend(0, "seen fraction", kRungColours[1]);
  return plot.image;
}

}  // namespace viewseq
