// Linked browsing in the studio's window: the Images dock (ImageBrowser). A click on a
// keyframe shows its acquisition image, a click on a map point the images that observed it;
// the dock's time scrubber runs through the acquisition, its frame marked on the map.
#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <algorithm>

#include "engine/mapping/map.h"
#include "widgets/image_browser.h"
#include "widgets/image_browsing.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"

namespace viewseq::widgets {

void MainWindow::AddImageBrowser(QMenu* view_menu, QAction* before) {
  auto* browser = new ImageBrowser(this);
  auto* dock = new QDockWidget(tr("Images"), this);
  dock->setObjectName(QStringLiteral("ImagesDock"));
  dock->setWidget(browser);
  addDockWidget(Qt::BottomDockWidgetArea, dock);
  // With the inspection docks, tabbed: a bottom dock has the width the wide acquisition
  // images need.
  if (auto* comparison = findChild<QDockWidget*>(QStringLiteral("ViewComparisonDock"))) {
    tabifyDockWidget(comparison, dock);
  }
  dock->hide();
  QAction* toggle = dock->toggleViewAction();
  toggle->setShortcut(QKeySequence(tr("Ctrl+I")));
  toggle->setToolTip(
      tr("Acquisition images: click a keyframe or a map point; scrub through "
         "the run (Ctrl+I)"));
  view_menu->insertAction(before, toggle);

  // Shown the first time, the bottom area gets a third of the window's height (like the
  // inspection docks, mainwindow_docks.cc, which give it half), unless one of them sized it.
  connect(dock, &QDockWidget::visibilityChanged, this, [this, dock](bool visible) {
    if (!visible || dock->isFloating() || dock->property("viewseqSized").toBool()) return;
    for (QDockWidget* other : findChildren<QDockWidget*>()) {
      if (dockWidgetArea(other) == Qt::BottomDockWidgetArea) {
        other->setProperty("viewseqSized", true);
      }
    }
    resizeDocks({dock}, {std::max(dock->sizeHint().height(), height() / 3)}, Qt::Vertical);
  });
  auto reveal = [dock] {
    dock->show();
    dock->raise();
  };
  connect(this, &MainWindow::SceneRebuilt, browser,
          [this, browser] { browser->SetRun(AcquisitionRun(CurrentDataset(), CurrentMap())); });
  connect(map_view(), &MapView::Picked, this, [this, browser, reveal](const MapPick& pick) {
    if (pick.kind == MapPick::Kind::kCamera) {
      if (browser->ShowFrame(pick.id)) reveal();
      return;
    }
    if (pick.kind != MapPick::Kind::kPoint) return;
    // The scene's points are the map's, unless a Build map job shows its map so far.
    const Map* map = CurrentMap();
    if (map == nullptr || pick.index < 0 || pick.index >= static_cast<int>(map->points.size()))
      return;
    const MapPoint& point = map->points[pick.index];
    if ((point.point_in_world - pick.position).norm() > 1e-6) return;
    browser->ShowPoint(pick.index, point.point_in_world,
                       KeyframesSeeing(*map, point.point_in_world, point.observations));
    reveal();
  });
  connect(browser, &ImageBrowser::FrameShown, this, [this, browser, dock](int index) {
    const std::vector<RunFrame>& run = browser->run();
    if (index < 0 || index >= static_cast<int>(run.size()) || dock->isHidden()) {
      map_view()->SetFrameMarker(std::nullopt);
    } else {
      map_view()->SetFrameMarker(run[index].position, run[index].forward);
    }
  });
  // Closing the dock takes the marker off the map; opening it again puts it back.
  connect(toggle, &QAction::toggled, this, [this, browser](bool shown) {
    const int index = browser->current_index();
    if (shown && index >= 0) {
      const RunFrame& f = browser->run()[index];
      map_view()->SetFrameMarker(f.position, f.forward);
    } else {
      map_view()->SetFrameMarker(std::nullopt);
    }
  });
}

}  // namespace viewseq::widgets
