// Map tools of the studio's window: the coverage overlay (View > Coverage: where a view can
// be generated well, predicted from the map alone by the engine's ViewCoveragePredictor, with
// the routes that leave the covered area flagged) and the measure tool (Route > Measure).
#include <QAction>
#include <QActionGroup>
#include <QLabel>
#include <QMenu>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <cmath>
#include <memory>
#include <optional>

#include "engine/core/log.h"
#include "engine/synthesis/view_coverage.h"
#include "widgets/job_runner.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"

namespace viewseq::widgets {
namespace {

// The score drawn as fully covered: about the acquisition road's own on the campus's
// visual-odometry map (0.83; 0.71, 0.48, 0.32, 0.14 and 0.07 at the study's bands 3, 6, 10,
// 20 and 30 m beside it).
constexpr double kFullCoverageScore = 0.8;
// Below this a place is flagged: from the study's 20 m band on, the generated views localise
// at half the rate they do on the road, or worse.
constexpr double kPoorCoverageScore = 0.15;

// What identifies the map a grid was computed for.
struct MapKey {
  std::string id;
  std::size_t keyframes = 0, points = 0;
  bool operator==(const MapKey&) const = default;
};

MapKey KeyOf(const Map& map) { return {map.id, map.keyframes.size(), map.points.size()}; }

// The overlay's state: the grid of the current map and the flags of the routes.
struct CoverageState {
  std::optional<MapKey> key;  // of the grid below
  ViewCoverageGrid grid;
  double ground_z = 0;
  bool pending = false;  // a job is wanted (started when the runner is free)
};

// Flags every visible route of `routes` on `grid`: where it leaves the covered area and its
// poorly covered locations (into `flags`); returns one line per problem for the Routes dock.
QStringList FlagRoutes(const ViewCoverageGrid& grid, const std::vector<SceneRoute>& routes,
                       const RouteDocument& document, std::vector<Eigen::Vector2d>* flags) {
  QStringList lines;
  for (const SceneRoute& route : routes) {
    const StudioRoute* r = document.Find(route.id);
    if (r != nullptr && !r->visible) continue;
    const QString name = QString::fromStdString(route.name);
    for (const CoverageGap& gap : FindCoverageGaps(grid, route.vertices, kPoorCoverageScore)) {
      flags->push_back(gap.begin);
      lines << (std::isnan(grid.ScoreAt(gap.begin))
                    ? MainWindow::tr("Route %1 leaves the mapped area near (%2, %3) m")
                    : MainWindow::tr("Route %1 leaves the covered area near (%2, %3) m"))
                   .arg(name)
                   .arg(gap.begin.x(), 0, 'f', 1)
                   .arg(gap.begin.y(), 0, 'f', 1);
    }
    int poor = 0;
    for (const SceneLocation& l : route.locations) {
      if (!(grid.ScoreAt(l.position.head<2>()) >= kPoorCoverageScore)) {
        flags->push_back(l.position.head<2>());
        ++poor;
      }
    }
    if (poor > 0) {
      lines << MainWindow::tr("Route %1: %2 of %3 locations poorly covered")
                   .arg(name)
                   .arg(poor)
                   .arg(route.locations.size());
    }
  }
  return lines;
}

// The overlay of the state's grid (none when it is empty).
MapCoverage CoverageOf(const CoverageState& state) {
  MapCoverage c;
  if (!state.grid.empty()) {
    c.origin = state.grid.origin;
    c.cell_m = state.grid.cell_m;
    c.cols = state.grid.cols;
    c.rows = state.grid.rows;
    c.score = state.grid.score;
    c.ground_z = state.ground_z;
    c.full_score = kFullCoverageScore;
  }
  return c;
}

}  // namespace

QWidget* MainWindow::AddMapTools(QMenu* view_menu, QMenu* route_menu, QToolBar* tools,
                                 QActionGroup* tool_group, bool show_coverage) {
  AddMeasureTool(route_menu, tools, tool_group);

  // The coverage overlay.
  auto* coverage =
      new QAction(QIcon(QStringLiteral(":/viewseq/icons/coverage.svg")), tr("&Coverage"), this);
  coverage->setObjectName("CoverageAction");
  coverage->setShortcut(QKeySequence(tr("Ctrl+Shift+C")));
  coverage->setCheckable(true);
  coverage->setToolTip(
      tr("Show where views can be generated well, predicted from the map (Ctrl+Shift+C)"));
  coverage->setStatusTip(tr("Show where views can be generated well, predicted from the map"));
  view_menu->addSeparator();
  view_menu->addAction(coverage);
  tools->addAction(coverage);

  auto* warning = new QLabel(this);
  warning->setObjectName("CoverageWarning");
  warning->setWordWrap(true);
  warning->setStyleSheet("color: #e05a3a;");
  warning->hide();

  ConnectCoverage(coverage, warning);
  coverage->setChecked(show_coverage);
  return warning;
}

void MainWindow::AddMeasureTool(QMenu* route_menu, QToolBar* tools, QActionGroup* tool_group) {
  MapView* view = map_view();
  // The measure tool: one of the map tools beside Select and Draw.
  auto* measure = new QAction(QIcon(QStringLiteral(":/viewseq/icons/measure.svg")),
                              tr("&Measure distance"), this);
  measure->setObjectName("MeasureToolAction");
  measure->setShortcut(QKeySequence(tr("M")));
  measure->setCheckable(true);
  measure->setToolTip(tr("Measure a distance on the map: click two points; Esc clears (M)"));
  measure->setStatusTip(tr("Measure a distance on the map: click two points; Esc clears"));
  tool_group->addAction(measure);
  route_menu->addAction(measure);
  tools->addAction(measure);
  connect(measure, &QAction::triggered, this, [this] { route_editor()->Finish(); });
  connect(measure, &QAction::toggled, view, &MapView::SetMeasureMode);
  auto show_distance = [this](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    statusBar()->showMessage(tr("Distance %1 m (dx %2 m, dy %3 m)")
                                 .arg((b - a).norm(), 0, 'f', 2)
                                 .arg(b.x() - a.x(), 0, 'f', 2)
                                 .arg(b.y() - a.y(), 0, 'f', 2));
  };
  connect(view, &MapView::MeasureChanged, this, show_distance);
  connect(view, &MapView::Measured, this, show_distance);
  connect(view, &MapView::MeasureCancelled, this, [this] { statusBar()->clearMessage(); });
}

void MainWindow::ConnectCoverage(QAction* coverage, QLabel* warning) {
  auto state = std::make_shared<CoverageState>();
  MapView* view = map_view();
  // The flags of every visible route: where it leaves the covered area and its poorly covered
  // locations.
  auto update_flags = [this, state, view, warning] {
    MapCoverage shown = view->coverage();
    shown.flags.clear();
    QStringList lines;
    if (!state->grid.empty()) {
      lines = FlagRoutes(state->grid, view->scene().routes, *routes(), &shown.flags);
    }
    view->SetCoverage(shown);
    const bool show = view->IsCoverageVisible() && !lines.isEmpty();
    warning->setText(lines.join('\n'));
    warning->setVisible(show);
    if (show) statusBar()->showMessage(lines.front(), 10000);
  };

  auto show_grid = [state, view, update_flags] {
    view->SetCoverage(CoverageOf(*state));
    update_flags();
  };

  // Starts the prediction for the current map when the overlay is on and the grid is not
  // for it; waits for the runner when another job runs.
  auto refresh = [this, state, view, show_grid] {
    if (!view->IsCoverageVisible()) return;
    const Map* map = CurrentMap();
    if (map == nullptr || map->keyframes.empty()) {
      state->key.reset();
      state->grid = ViewCoverageGrid();
      show_grid();
      statusBar()->showMessage(tr("Coverage needs a map: build or open one"), 8000);
      return;
    }
    if (state->key == KeyOf(*map)) return;
    auto copy = std::make_shared<const Map>(*map);
    const MapKey key = KeyOf(*map);
    state->pending = !jobs()->Start(
        tr("Predict coverage"), [state, copy, key, show_grid](const Progress& progress) {
          const ViewSynthesizer synthesizer(*copy);
          const ViewCoveragePredictor predictor(synthesizer);
          ViewCoverageGrid grid = ComputeViewCoverageGrid(predictor, {}, progress);
          const double ground = GroundHeightOfMap(*copy);
          // Without a ground plane in the map: the camera height the campus uses.
          const double ground_z = std::isfinite(ground) ? ground : grid.height_m - 1.6;
          return std::function<void()>(
              [state, key, grid = std::move(grid), ground_z, show_grid]() mutable {
                state->key = key;
                state->grid = std::move(grid);
                state->ground_z = ground_z;
                show_grid();
              });
        });
  };

  connect(coverage, &QAction::toggled, this, [view, warning, refresh, update_flags](bool on) {
    view->SetCoverageVisible(on);
    if (on) refresh();
    update_flags();
    if (!on) warning->hide();
  });
  connect(this, &MainWindow::SceneRebuilt, this, [refresh, update_flags] {
    refresh();
    update_flags();
  });
  connect(routes(), &RouteDocument::RoutesChanged, this, [update_flags] { update_flags(); });
  // After the runner has finished its own bookkeeping.
  connect(jobs(), &JobRunner::Idle, this, [this, state, refresh] {
    if (state->pending) QTimer::singleShot(0, this, refresh);
  });
}

}  // namespace viewseq::widgets
