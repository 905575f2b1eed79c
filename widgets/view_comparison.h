#pragma once

#include <QWidget>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/object_class.h"

class QCheckBox;
class QLabel;

namespace viewseq::widgets {

class ViewCanvas;

// One image of the comparison and what the object recogniser made of it.
struct ComparedView {
  cv::Mat image_bgr;                        // CV_8UC3; empty = not available
  std::vector<cv::Rect> window_rects;       // recognition windows, image pixels
  std::vector<ObjectClass> window_classes;  // recognised class per window (may be empty)
  std::optional<double> ssim;               // against the actual view, 0..1
  std::optional<double> label_agreement;    // fraction of windows whose class matches actual
};

// What the comparison shows for one location of the route.
struct ComparisonLocation {
  std::string name;  // e.g. "location 4 (12.0 m)"
  ComparedView actual;
  ComparedView proposed;
  ComparedView scaled;
};

// Fills ssim and label_agreement of proposed and scaled against actual (when actual has an
// image; otherwise they are cleared). Images of another size are compared after resizing to
// the actual's size. Label agreement counts windows present in both class lists.
void ComputeComparisonFigures(ComparisonLocation* location);

// Fraction of windows with equal classes (over the shorter list); nullopt when either is empty.
std::optional<double> LabelAgreement(const std::vector<ObjectClass>& a,
                                     const std::vector<ObjectClass>& b);

// Structural similarity of two images of equal size (greyscale, 11x11 Gaussian window,
// the usual constants), mean over the image. Throws InputError on empty or mismatched inputs.
double ComputeSsim(const cv::Mat& a_bgr, const cv::Mat& b_bgr);

// Actual, proposed and scaled views of the selected location side by side at the same size,
// with SSIM and label agreement under each, an overlay toggle for the recognised classes
// (tree green, building pink, uniform blue; sky unmarked) and its legend. Left/Right (or
// PageUp/PageDown) step through locations. GUI thread only.
class ViewComparison : public QWidget {
  Q_OBJECT

 public:
  enum Column { kActual = 0, kProposed = 1, kScaled = 2 };

  explicit ViewComparison(QWidget* parent = nullptr);

  // Replaces the locations and selects the first (or none when empty).
  void SetLocations(std::vector<ComparisonLocation> locations);
  // Replaces one location's data (live preview updates proposed and scaled).
  void UpdateLocation(int index, ComparisonLocation location);
  int LocationCount() const { return static_cast<int>(locations_.size()); }
  int CurrentIndex() const { return current_; }
  const ComparisonLocation* CurrentLocation() const;

  bool OverlayVisible() const { return overlay_visible_; }
  // The canvas of one column (tests, screenshots).
  ViewCanvas* Canvas(Column column) const { return canvases_[column]; }
  // The figures line under one column, as displayed.
  QString FiguresText(Column column) const;

 public slots:
  // Selects a location (clamped); emits CurrentLocationChanged when it changes.
  void SetCurrentIndex(int index);
  void SetOverlayVisible(bool visible);
  void Next();
  void Previous();

 signals:
  // The selected location changed (the map view follows).
  void CurrentLocationChanged(int index);

 protected:
  void keyPressEvent(QKeyEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void SyncDisplaySize();
  void Refresh();

  std::vector<ComparisonLocation> locations_;
  int current_ = -1;
  bool overlay_visible_ = true;
  QLabel* title_ = nullptr;
  QCheckBox* overlay_box_ = nullptr;
  std::array<ViewCanvas*, 3> canvases_{};
  std::array<QLabel*, 3> headers_{};
  std::array<QLabel*, 3> figures_{};
};

}  // namespace viewseq::widgets
