#include "engine/pipeline/experiment_outputs.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace viewseq {
namespace {

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw IoError("could not encode " + path.string());
  WriteFileAtomically(path, std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string TwoDigits(int i) {
  char b[16];
  std::snprintf(b, sizeof(b), "%02d", i);
  return b;
}

cv::Mat Label(cv::Mat image, const std::string& text) {
  cv::putText(image, text, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  cv::putText(image, text, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return image;
}

}  // namespace

cv::Mat DrawWindowLabels(const cv::Mat& image, const WindowGrid& grid,
                         const std::vector<WindowRecognition>& windows) {
  cv::Mat out;
  cv::Mat faded = image * 0.6 + cv::Scalar(60, 60, 60);
  faded.copyTo(out);
  const int radius = std::max(2, grid.window_px / 3);
  for (int w = 0; w < grid.count() && w < static_cast<int>(windows.size()); ++w) {
    const ObjectClass c = windows[w].label;
    if (c == ObjectClass::kSky || c == ObjectClass::kVoid) continue;
    const auto bgr = ObjectClassColorBgr(c);
    const cv::Rect r = grid.WindowRect(w);
    cv::circle(out, cv::Point(r.x + r.width / 2, r.y + r.height / 2), radius,
               cv::Scalar(bgr[0], bgr[1], bgr[2]), cv::FILLED, cv::LINE_AA);
  }
  return out;
}

cv::Mat DrawViewComparison(const ExperimentReport& report) {
  std::vector<cv::Mat> rows;
  const char* names = "ABC";
  for (int p = 0; p < 3; ++p) {
    const int l = report.picture_locations[p];
    std::vector<cv::Mat> top, bottom;
    for (int m = 0; m < kViewMethodCount; ++m) {
      const MethodResult& r = report.methods[m];
      if (l < 0 || l >= static_cast<int>(r.views.size()) || r.views[l].empty()) continue;
      const int centre = static_cast<int>(r.views[l].size()) / 2;
      const std::string title = std::string(1, names[p]) + " (" + report.locations[l].id + ") " +
                                ViewMethodName(static_cast<ViewMethod>(m));
      top.push_back(Label(r.views[l][centre].clone(), title));
      bottom.push_back(
          DrawWindowLabels(r.views[l][centre], report.grid, r.view_windows[l][centre]));
    }
    if (top.empty()) continue;
    cv::Mat a, b, both;
    cv::hconcat(top, a);
    cv::hconcat(bottom, b);
    cv::vconcat(a, b, both);
    rows.push_back(both);
  }
  if (rows.empty()) return {};
  cv::Mat out;
  cv::vconcat(rows, out);
  return out;
}

cv::Mat DrawBeliefImage(const ExperimentReport& report, ViewMethod method) {
  const MethodResult& r = report.Method(method);
  const int inputs = static_cast<int>(r.beliefs.size());
  const int n = inputs > 0 ? static_cast<int>(r.beliefs[0].size()) : 0;
  if (inputs == 0 || n == 0) return {};
  const int cell_w = std::max(6, 600 / inputs), cell_h = 20, left = 50, top = 24;
  cv::Mat out(top + n * cell_h + 6, left + inputs * cell_w + 6, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < inputs; ++i) {
    for (int l = 0; l < n; ++l) {
      const double b = std::clamp(r.beliefs[i][l], 0.0, 1.0);
      const int v = static_cast<int>(255 * (1.0 - std::sqrt(b)));
      const cv::Rect cell(left + i * cell_w, top + l * cell_h, cell_w, cell_h);
      cv::rectangle(out, cell, cv::Scalar(v, v, v), cv::FILLED);
      if (r.true_location[i] == l) cv::rectangle(out, cell, cv::Scalar(0, 0, 230), 1);
    }
  }
  for (int l = 0; l < n && l < static_cast<int>(report.locations.size()); ++l) {
    cv::putText(out, report.locations[l].id, cv::Point(4, top + l * cell_h + 14),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  char title[160];
  std::snprintf(title, sizeof(title), "%s: belief per input (recognition %.1f %%, highest %.1f %%)",
                ViewMethodName(method), r.metrics.recognition_rate, r.metrics.highest_score_rate);
  cv::putText(out, title, cv::Point(4, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return out;
}

void WriteExperimentOutputs(const ExperimentReport& report, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  if (report.recognizer) report.recognizer->Save(dir / "models" / "objects.svm");
  for (int m = 0; m < kViewMethodCount; ++m) {
    const MethodResult& r = report.methods[m];
    const std::string name = ViewMethodName(static_cast<ViewMethod>(m));
    if (r.models) r.models->Save(dir / "models" / name);
    for (std::size_t l = 0; l < r.views.size() && l < report.locations.size(); ++l) {
      for (std::size_t v = 0; v < r.views[l].size(); ++v) {
        WritePng(dir / "views" / name / report.locations[l].id / (TwoDigits(v) + ".png"),
                 r.views[l][v]);
      }
    }
  }
  const int per = report.options.inputs_per_location;
  for (std::size_t i = 0; i < report.test_inputs.size(); ++i) {
    const int l = report.Method(ViewMethod::kActual).true_location.empty()
                      ? static_cast<int>(i) / per
                      : report.Method(ViewMethod::kActual).true_location[i];
    if (l >= static_cast<int>(report.locations.size())) break;
    WritePng(
        dir / "test" / report.locations[l].id / (TwoDigits(static_cast<int>(i) % per) + ".png"),
        report.test_inputs[i]);
  }
  const cv::Mat comparison = DrawViewComparison(report);
  if (!comparison.empty()) WritePng(dir / "views_abc.png", comparison);
  for (int m = 0; m < kViewMethodCount; ++m) {
    const cv::Mat belief = DrawBeliefImage(report, static_cast<ViewMethod>(m));
    if (!belief.empty()) {
      WritePng(dir / ("belief_" + std::string(ViewMethodName(static_cast<ViewMethod>(m))) + ".png"),
               belief);
    }
  }
  WriteFileAtomically(dir / "report.md", report.ToMarkdown());
  WriteFileAtomically(dir / "report.json", report.ToJson().dump(1) + "\n");
}

}  // namespace viewseq
