#pragma once

// Shared by the widget tests that run the whole studio window: the small built-in campus they
// start from, and a screenshot of the window with its GL map composed in.
#include <QImage>
#include <QPainter>
#include <QPoint>
#include <QTemporaryDir>

#include <Eigen/Core>

#include "widgets/main_window.h"
#include "widgets/map_view.h"

namespace viewseq::widgets::testing {

// A campus cache of one test's own (XDG_CACHE_HOME): the studio tests that ctest -j runs at
// once would otherwise clear or read each other's. Install() in initTestCase.
class OwnCache {
 public:
  bool Install() {
    if (!dir_.isValid()) return false;
    qputenv("XDG_CACHE_HOME", dir_.path().toUtf8());
    return true;
  }

 private:
  QTemporaryDir dir_;
};

// The built-in campus without background builds, dialogs or saved window state; `frames` and
// `width` choose a small acquisition (0 frames: the full route).
inline StudioOptions SmallCampus(int frames = 0, int width = 512) {
  StudioOptions o;
  o.build_campus = false;
  o.restore_state = false;
  o.campus_frames = frames;
  o.campus_width = width;
  return o;
}

// The logical widget position of a ground point; (-1, -1) when it does not project.
inline QPoint WidgetPosition(MapView* view, const Eigen::Vector2d& p) {
  const auto q = view->ProjectToWidget(Eigen::Vector3d(p.x(), p.y(), 0));
  return q ? q->toPoint() : QPoint(-1, -1);
}

// The window as shown: QWidget::grab() leaves the GL map blank, so its snapshot (with the
// legend over it) is drawn in.
inline QImage GrabWindow(MainWindow& w) {
  QImage shot = w.grab().toImage();
  QPainter painter(&shot);
  painter.drawImage(QRect(w.map_view()->mapTo(&w, QPoint(0, 0)), w.map_view()->size()),
                    w.map_view()->Snapshot());
  painter.end();
  return shot;
}

}  // namespace viewseq::widgets::testing
