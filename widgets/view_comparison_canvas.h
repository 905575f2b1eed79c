#pragma once

#include <QColor>
#include <QImage>
#include <QWidget>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/object_class.h"

namespace viewseq::widgets {

// Converts a CV_8UC3 BGR (or CV_8UC1 grey) image to a deep-copied QImage (RGB888).
QImage QImageFromBgr(const cv::Mat& image);

// The Qt colour of an object class (engine/core/object_class.h overlay colours).
QColor ObjectClassQColor(ObjectClass object_class);

// Draws one image scaled to fit (aspect kept, centred) with optional per-window overlays:
// object-class markers (the paper's Fig. 8), translucent per-window tints (inspector
// colourings), the window grid and a highlighted window. Clicking or dragging over the image
// reports the window under the pointer. Used by the comparison, the inspector and the
// labelling tool. GUI thread only.
class ViewCanvas : public QWidget {
  Q_OBJECT

 public:
  explicit ViewCanvas(QWidget* parent = nullptr);

  // Replaces the image (deep copy); an empty image shows `placeholder` instead.
  void SetImage(const cv::Mat& image_bgr);
  void SetPlaceholder(const QString& text);
  // Window rectangles in image pixels; clears markers, tints and the highlight when the
  // count changes.
  void SetWindows(std::vector<cv::Rect> windows);
  // One class per window; sky, void and other are not marked. Empty = no markers.
  void SetMarkers(std::vector<ObjectClass> classes);
  void SetMarkersVisible(bool visible);
  // One colour per window drawn as a translucent fill; empty = none.
  void SetTints(std::vector<QColor> tints);
  void SetGridVisible(bool visible);
  // The outlined window, or -1 for none.
  void SetHighlightedWindow(int window);
  // When set, the box (bounded by the widget) the image is fitted into, centred; the
  // comparison sets one box on its three canvases so that they draw at exactly one size.
  void SetDisplaySize(std::optional<QSize> size);

  bool HasImage() const { return !image_.isNull(); }
  QSize ImageSize() const { return image_.size(); }
  int WindowCount() const { return static_cast<int>(windows_.size()); }
  const std::vector<ObjectClass>& markers() const { return markers_; }
  bool MarkersVisible() const { return markers_visible_; }
  int HighlightedWindow() const { return highlighted_; }
  // Where the image is drawn, in widget coordinates (empty without an image).
  QRect ImageRectInWidget() const;
  // The window containing a widget position, or -1.
  int WindowAt(const QPoint& widget_pos) const;
  // The centre of a window in widget coordinates (for tests and tooltips).
  QPoint WindowCentreInWidget(int window) const;

  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 signals:
  void WindowClicked(int window);
  // Emitted while the left button is dragged over windows (once per window entered).
  void WindowPainted(int window);
  // Emitted at the end of a press-drag-release gesture.
  void PaintFinished();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  QRectF WindowRectInWidget(int window) const;

  QImage image_;
  QString placeholder_;
  std::vector<cv::Rect> windows_;
  std::vector<ObjectClass> markers_;
  std::vector<QColor> tints_;
  bool markers_visible_ = true;
  bool grid_visible_ = false;
  int highlighted_ = -1;
  std::optional<QSize> display_size_;
  bool dragging_ = false;
  int last_painted_ = -1;
};

}  // namespace viewseq::widgets
