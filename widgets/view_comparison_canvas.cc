#include "widgets/view_comparison_canvas.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace viewseq::widgets {

QImage QImageFromBgr(const cv::Mat& image) {
  if (image.empty()) return {};
  cv::Mat rgb;
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  } else if (image.type() == CV_8UC1) {
    cv::cvtColor(image, rgb, cv::COLOR_GRAY2RGB);
  } else if (image.type() == CV_8UC4) {
    cv::cvtColor(image, rgb, cv::COLOR_BGRA2RGB);
  } else {
    return {};
  }
  QImage wrapped(rgb.data, rgb.cols, rgb.rows, static_cast<qsizetype>(rgb.step),
                 QImage::Format_RGB888);
  return wrapped.copy();
}

QColor ObjectClassQColor(ObjectClass object_class) {
  const auto bgr = ObjectClassColorBgr(object_class);
  return QColor(bgr[2], bgr[1], bgr[0]);
}

ViewCanvas::ViewCanvas(QWidget* parent) : QWidget(parent) {
  setMouseTracking(false);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  placeholder_ = tr("no image");
}

void ViewCanvas::SetImage(const cv::Mat& image_bgr) {
  image_ = QImageFromBgr(image_bgr);
  updateGeometry();
  update();
}

void ViewCanvas::SetPlaceholder(const QString& text) {
  placeholder_ = text;
  update();
}

void ViewCanvas::SetWindows(std::vector<cv::Rect> windows) {
  if (windows.size() != windows_.size()) {
    markers_.clear();
    tints_.clear();
    highlighted_ = -1;
  }
  windows_ = std::move(windows);
  update();
}

void ViewCanvas::SetMarkers(std::vector<ObjectClass> classes) {
  markers_ = std::move(classes);
  update();
}

void ViewCanvas::SetMarkersVisible(bool visible) {
  markers_visible_ = visible;
  update();
}

void ViewCanvas::SetTints(std::vector<QColor> tints) {
  tints_ = std::move(tints);
  update();
}

void ViewCanvas::SetGridVisible(bool visible) {
  grid_visible_ = visible;
  update();
}

void ViewCanvas::SetHighlightedWindow(int window) {
  highlighted_ = (window >= 0 && window < WindowCount()) ? window : -1;
  update();
}

void ViewCanvas::SetDisplaySize(std::optional<QSize> size) {
  if (display_size_ == size) return;
  display_size_ = size;
  update();
}

QSize ViewCanvas::sizeHint() const {
  if (!image_.isNull()) return image_.size().boundedTo(QSize(640, 480));
  return {320, 240};
}

QSize ViewCanvas::minimumSizeHint() const { return {160, 120}; }

QRect ViewCanvas::ImageRectInWidget() const {
  if (image_.isNull()) return {};
  const QSize box = display_size_ ? display_size_->boundedTo(size()) : size();
  QSize target = image_.size().scaled(box, Qt::KeepAspectRatio);
  if (target.isEmpty()) return {};
  return QRect(QPoint((width() - target.width()) / 2, (height() - target.height()) / 2), target);
}

QRectF ViewCanvas::WindowRectInWidget(int window) const {
  const QRect area = ImageRectInWidget();
  if (area.isEmpty() || window < 0 || window >= WindowCount()) return {};
  const double sx = static_cast<double>(area.width()) / image_.width();
  const double sy = static_cast<double>(area.height()) / image_.height();
  const cv::Rect& r = windows_[window];
  return QRectF(area.x() + r.x * sx, area.y() + r.y * sy, r.width * sx, r.height * sy);
}

int ViewCanvas::WindowAt(const QPoint& widget_pos) const {
  const QRect area = ImageRectInWidget();
  if (area.isEmpty() || !area.contains(widget_pos)) return -1;
  const double x = (widget_pos.x() - area.x() + 0.5) * image_.width() / area.width();
  const double y = (widget_pos.y() - area.y() + 0.5) * image_.height() / area.height();
  for (int i = 0; i < WindowCount(); ++i) {
    const cv::Rect& r = windows_[i];
    if (x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height) return i;
  }
  return -1;
}

QPoint ViewCanvas::WindowCentreInWidget(int window) const {
  return WindowRectInWidget(window).center().toPoint();
}

void ViewCanvas::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().color(QPalette::Dark));
  const QRect area = ImageRectInWidget();
  if (area.isEmpty()) {
    painter.setPen(palette().color(QPalette::BrightText));
    painter.drawText(rect(), Qt::AlignCenter, placeholder_);
    return;
  }
  painter.setRenderHint(QPainter::SmoothPixmapTransform, true);
  painter.drawImage(area, image_);
  painter.setRenderHint(QPainter::Antialiasing, true);

  for (int i = 0; i < WindowCount() && i < static_cast<int>(tints_.size()); ++i) {
    if (!tints_[i].isValid() || tints_[i].alpha() == 0) continue;
    painter.fillRect(WindowRectInWidget(i), tints_[i]);
  }
  if (grid_visible_) {
    painter.setPen(QPen(QColor(255, 255, 255, 90), 1));
    painter.setBrush(Qt::NoBrush);
    for (int i = 0; i < WindowCount(); ++i) painter.drawRect(WindowRectInWidget(i));
  }
  if (markers_visible_) {
    // Fig. 8 style: a filled disc with a dark rim at each window centre; sky, void and
    // other windows carry no marker.
    for (int i = 0; i < WindowCount() && i < static_cast<int>(markers_.size()); ++i) {
      const ObjectClass c = markers_[i];
      if (c != ObjectClass::kTree && c != ObjectClass::kBuilding && c != ObjectClass::kUniform) {
        continue;
      }
      const QRectF r = WindowRectInWidget(i);
      const double radius = std::max(2.0, 0.28 * std::min(r.width(), r.height()));
      painter.setPen(QPen(QColor(20, 20, 20, 200), 1));
      painter.setBrush(ObjectClassQColor(c));
      painter.drawEllipse(r.center(), radius, radius);
    }
  }
  if (highlighted_ >= 0) {
    const QRectF r = WindowRectInWidget(highlighted_);
    painter.setBrush(Qt::NoBrush);
    painter.setPen(QPen(QColor(0, 0, 0), 4));
    painter.drawRect(r);
    painter.setPen(QPen(QColor(255, 230, 0), 2));
    painter.drawRect(r);
  }
}

void ViewCanvas::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return QWidget::mousePressEvent(event);
  const int window = WindowAt(event->position().toPoint());
  dragging_ = true;
  last_painted_ = window;
  if (window >= 0) {
    emit WindowClicked(window);
    emit WindowPainted(window);
  }
  event->accept();
}

void ViewCanvas::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging_ || !(event->buttons() & Qt::LeftButton)) return QWidget::mouseMoveEvent(event);
  const int window = WindowAt(event->position().toPoint());
  if (window >= 0 && window != last_painted_) {
    last_painted_ = window;
    emit WindowPainted(window);
  }
  event->accept();
}

void ViewCanvas::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !dragging_) return QWidget::mouseReleaseEvent(event);
  dragging_ = false;
  last_painted_ = -1;
  emit PaintFinished();
  event->accept();
}

}  // namespace viewseq::widgets
