// The main window's layout: the side and bottom docks, the status bar, the saved or default
// geometry kept on the screen, View > Reset layout.
#include "widgets/main_window_impl.h"

namespace viewseq::widgets {

void MainWindow::AddDocks(Parts& parts) {
  Impl& d = *impl_;
  d.layers = new LayerPanel(d.view, this);
  parts.layer_dock = new QDockWidget(tr("Layers"), this);
  parts.layer_dock->setObjectName("LayersDock");
  // The side docks scroll rather than force the window taller than a small screen.
  auto scrolled = [this](QWidget* page) {
    auto* area = new QScrollArea(this);
    area->setWidget(page);
    area->setWidgetResizable(true);
    area->setFrameShape(QFrame::NoFrame);
    area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    area->setMinimumWidth(page->minimumSizeHint().width());
    return area;
  };
  parts.layer_dock->setWidget(scrolled(d.layers));
  addDockWidget(Qt::LeftDockWidgetArea, parts.layer_dock);
  d.route_list = new RouteListPanel(d.routes, d.editor, this);
  parts.route_dock = new QDockWidget(tr("Routes"), this);
  parts.route_dock->setObjectName("RoutesDock");
  parts.route_page = new QWidget(this);
  d.route_page_layout = new QVBoxLayout(parts.route_page);
  d.route_page_layout->setContentsMargins(0, 0, 0, 0);
  d.route_page_layout->addWidget(d.route_list, 1);
  parts.route_dock->setWidget(scrolled(parts.route_page));
  addDockWidget(Qt::LeftDockWidgetArea, parts.route_dock);
  // One above the other they do not fit 700 px of height with a bottom dock open: tabbed,
  // the Routes dock (where the workflow is) in front.
  tabifyDockWidget(parts.layer_dock, parts.route_dock);
  parts.route_dock->raise();
  d.log = new LogPanel(this);
  d.log->InstallAsEngineSink();
  parts.log_dock = new QDockWidget(tr("Log"), this);
  parts.log_dock->setObjectName("LogDock");
  parts.log_dock->setWidget(d.log);
  addDockWidget(Qt::BottomDockWidgetArea, parts.log_dock);
  parts.log_dock->hide();
  d.package_views = new PackageViewsPanel(this);
  d.package_dock = new QDockWidget(tr("Package views"), this);
  d.package_dock->setObjectName("PackageViewsDock");
  d.package_dock->setWidget(d.package_views);
  addDockWidget(Qt::RightDockWidgetArea, d.package_dock);
  d.package_dock->hide();
}

void MainWindow::AddStatusBar() {
  Impl& d = *impl_;
  // Status bar: message, cursor position, job progress and Cancel.
  d.status_text = new QLabel(this);
  d.hover_text = new QLabel(this);
  d.progress = new QProgressBar(this);
  d.progress->setRange(0, 1000);
  d.progress->setMaximumWidth(220);
  d.progress->setTextVisible(true);
  d.progress->setAccessibleName(tr("Job progress"));
  d.progress->hide();
  d.cancel = new QPushButton(QIcon(":/viewseq/icons/cancel.svg"), tr("Cancel"), this);
  d.cancel->setToolTip(tr("Cancel the running job; the project stays as it was"));
  d.cancel->setAccessibleName(tr("Cancel job"));
  d.cancel->hide();
  statusBar()->addWidget(d.status_text, 1);
  statusBar()->addPermanentWidget(d.hover_text);
  statusBar()->addPermanentWidget(d.progress);
  statusBar()->addPermanentWidget(d.cancel);
  connect(d.cancel, &QPushButton::clicked, d.jobs, &JobRunner::Cancel);
}

bool MainWindow::RestoreLayout() {
  Impl& d = *impl_;
  // Docks at the bottom span the whole width (the comparison needs it), the side docks the
  // height above them.
  setCorner(Qt::BottomLeftCorner, Qt::BottomDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::BottomDockWidgetArea);
  // A dock that is opened may ask for more room than the screen has.
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    auto keep = [this] { QTimer::singleShot(0, this, [this] { impl_->KeepOnScreen(); }); };
    connect(dock, &QDockWidget::visibilityChanged, this, keep);
  }
  d.default_state = saveState();
  bool first_start = true;
  if (d.options.restore_state) {
    QSettings settings;
    first_start = !settings.contains("mainWindow/geometry");
    restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
    restoreState(settings.value("mainWindow/state").toByteArray());
  }
  if (first_start) d.FitDefaultSize();
  d.KeepOnScreen(/*place_floating_docks=*/true);
  d.UpdateRecentMenu();
  return first_start;
}

QRect MainWindow::Impl::AvailableScreen() const {
  const QScreen* screen = self->screen() ? self->screen() : QGuiApplication::primaryScreen();
  return screen ? screen->availableGeometry() : QRect(0, 0, 1280, 800);
}

void MainWindow::Impl::FitDefaultSize() {
  const QRect screen = AvailableScreen();
  const int w = std::min(1280, std::max(std::min(1024, screen.width()), screen.width() * 9 / 10));
  const int h = std::min(800, std::max(std::min(700, screen.height()), screen.height() * 9 / 10));
  self->resize(w, h);
  self->move(screen.center() - QPoint(w / 2, h / 2));
}

void MainWindow::Impl::KeepOnScreen(bool place_floating_docks) {
  if (self->isMaximized() || self->isFullScreen()) return;
  const QRect screen = AvailableScreen();
  QRect g = self->frameGeometry();
  const QSize frame = g.size() - self->size();
  const QSize size = self->size().boundedTo(screen.size() - frame);
  if (size != self->size()) self->resize(size);
  g = self->frameGeometry();
  QPoint at = g.topLeft();
  at.setX(
      std::clamp(at.x(), screen.left(), std::max(screen.left(), screen.right() - g.width() + 1)));
  at.setY(
      std::clamp(at.y(), screen.top(), std::max(screen.top(), screen.bottom() - g.height() + 1)));
  if (at != g.topLeft()) self->move(at);
  // At the start, floating docks come back beside the window rather than on top of it, and
  // on screen (later the user places them).
  if (!place_floating_docks) return;
  for (QDockWidget* dock : self->findChildren<QDockWidget*>()) {
    if (!dock->isFloating() || !dock->isVisible()) continue;
    QRect d = dock->frameGeometry();
    d.setSize(d.size().boundedTo(screen.size()));
    if (d.intersects(self->frameGeometry())) {
      const int right = self->frameGeometry().right() + 1;
      d.moveLeft(right + d.width() <= screen.right() ? right : screen.left());
    }
    d.moveTop(
        std::clamp(d.top(), screen.top(), std::max(screen.top(), screen.bottom() - d.height())));
    dock->setGeometry(d);
  }
}

void MainWindow::Impl::ResetLayout() {
  self->restoreState(default_state);
  for (QDockWidget* dock : self->findChildren<QDockWidget*>()) dock->setFloating(false);
  self->restoreState(default_state);
  KeepOnScreen();
  status_text->setText(tr("Layout reset"));
}

}  // namespace viewseq::widgets
