#pragma once

#include <QImage>
#include <QString>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

// Helpers of the inspection widget tests (QtTest): deterministic images and baseline
// comparison of screenshots.
namespace viewseq::widgets::testing {

// A deterministic textured test image: smooth gradients plus a checker that depends on `seed`.
inline cv::Mat TestImage(int width, int height, int seed) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int v = ((x / 8 + y / 8 + seed) % 2) * 60;
      image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>((x * 255) / width), static_cast<uchar>(40 + v + seed * 10),
                    static_cast<uchar>((y * 255) / height));
    }
  }
  return image;
}

// Compares a screenshot with the baseline PNG tests/data/<name>.png. Pixels may differ by up
// to `pixel_tolerance` per channel; at most `max_bad_fraction` of them may exceed it. On
// failure (or a missing baseline) the output and a diff image are written to the test output
// folder and the message names them. VIEWSEQ_UPDATE_BASELINES=1 rewrites the baseline.
// Returns an empty string on success, else the failure message.
inline std::string CompareWithBaseline(const QImage& shot, const std::string& name,
                                       int pixel_tolerance = 48, double max_bad_fraction = 0.01) {
  const std::filesystem::path baseline =
      std::filesystem::path(VIEWSEQ_SOURCE_DIR) / "tests/data" / (name + ".png");
  const std::filesystem::path out_dir = VIEWSEQ_TEST_OUTPUT_DIR;
  const QImage actual = shot.convertToFormat(QImage::Format_RGB32);
  if (std::getenv("VIEWSEQ_UPDATE_BASELINES")) {
    return actual.save(QString::fromStdString(baseline.string())) ? ""
                                                                  : "cannot write the baseline";
  }
  const std::string out_path = (out_dir / (name + ".out.png")).string();
  const std::string diff_path = (out_dir / (name + ".diff.png")).string();
  QImage expected(QString::fromStdString(baseline.string()));
  if (expected.isNull()) {
    actual.save(QString::fromStdString(out_path));
    return "no baseline " + baseline.string() + "; output written to " + out_path;
  }
  expected = expected.convertToFormat(QImage::Format_RGB32);
  if (expected.size() != actual.size()) {
    actual.save(QString::fromStdString(out_path));
    return "screenshot size differs from " + baseline.string() + "; see " + out_path;
  }
  QImage diff(actual.size(), QImage::Format_RGB32);
  long bad = 0;
  for (int y = 0; y < actual.height(); ++y) {
    for (int x = 0; x < actual.width(); ++x) {
      const QRgb a = actual.pixel(x, y), e = expected.pixel(x, y);
      const int d = std::max({std::abs(qRed(a) - qRed(e)), std::abs(qGreen(a) - qGreen(e)),
                              std::abs(qBlue(a) - qBlue(e))});
      if (d > pixel_tolerance) ++bad;
      diff.setPixel(x, y, qRgb(std::min(255, d * 4), d > pixel_tolerance ? 255 : 0, 0));
    }
  }
  const double fraction = static_cast<double>(bad) / (actual.width() * actual.height());
  if (fraction <= max_bad_fraction) return "";
  actual.save(QString::fromStdString(out_path));
  diff.save(QString::fromStdString(diff_path));
  return "screenshot differs from " + baseline.string() + " in " +
         std::to_string(100.0 * fraction) + " % of pixels; see " + out_path + " and " + diff_path;
}

}  // namespace viewseq::widgets::testing

// Fails the current QtTest function unless the screenshot matches its baseline.
#define VIEWSEQ_EXPECT_BASELINE(shot, name)                                   \
  do {                                                                        \
    const std::string viewseq_baseline_error =                                \
        ::viewseq::widgets::testing::CompareWithBaseline((shot), (name));     \
    QVERIFY2(viewseq_baseline_error.empty(), viewseq_baseline_error.c_str()); \
  } while (false)
