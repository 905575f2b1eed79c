// The map view: the public interface over MapView::Impl (map_view_impl.h) and the GL
// context it shares with VTK.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

// In gl_context_util.cc, which does not see GLEW (QOpenGLContext refuses to follow it).
bool IsWidgetContextCurrent(const QOpenGLWidget* widget);

MapView::MapView(QWidget* parent) : QOpenGLWidget(parent), impl_(std::make_unique<Impl>()) {
  impl_->self = this;
  impl_->Setup();
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  setMinimumSize(200, 150);
  setAccessibleName(tr("Map view"));
  setToolTip(tr("Map: wheel zooms, middle or left drag pans, right drag rotates in 3D view"));
  impl_->legend = new CoverageLegend(this);
  impl_->legend->hide();
  impl_->PlaceLegend();
}

MapView::~MapView() {
  if (impl_->initialized) {
    makeCurrent();
    impl_->window->Finalize();
    doneCurrent();
  }
}

void MapView::SetScene(const MapScene& scene, bool fit) {
  impl_->scene = scene;
  scene.Bounds(&impl_->bounds_min, &impl_->bounds_max);
  impl_->RebuildStatic();
  impl_->ApplyVisibility();
  if (fit) impl_->Fit();
  update();
}

const MapScene& MapView::scene() const { return impl_->scene; }

void MapView::SetRoutes(const std::vector<SceneRoute>& routes) {
  impl_->scene.routes = routes;
  impl_->RebuildRoutes();
  impl_->ApplyVisibility();
  update();
}

void MapView::SetLayerVisible(MapLayer layer, bool visible) {
  impl_->visible[static_cast<int>(layer)] = visible;
  impl_->ApplyVisibility();
  update();
}

bool MapView::IsLayerVisible(MapLayer layer) const {
  return impl_->visible[static_cast<int>(layer)];
}

void MapView::SetPointColoring(PointColoring coloring) {
  impl_->coloring = coloring;
  impl_->RebuildPoints();
  update();
}

PointColoring MapView::point_coloring() const { return impl_->coloring; }

void MapView::SetPointSize(double pixels) {
  impl_->point_size = std::clamp(pixels, 1.0, 20.0);
  impl_->points.actor->GetProperty()->SetPointSize(
      static_cast<float>(impl_->point_size * impl_->Dpr()));
  update();
}

double MapView::point_size() const { return impl_->point_size; }

void MapView::SetOverlay(const MapOverlay& overlay) {
  PolyBuilder lines, patches;
  const Rgb orange{1.0, 0.6, 0.1}, red{1.0, 0.15, 0.15}, cyan{0.2, 0.85, 0.95};
  for (const auto& [a, b] : overlay.segments)
    lines.Line(lines.Add(a, orange), lines.Add(b, orange));
  for (const Eigen::Vector3d& p : overlay.points) lines.Vertex(lines.Add(p, red));
  for (const auto& q : overlay.patches) {
    patches.Polygon({patches.Add(q[0], cyan), patches.Add(q[1], cyan), patches.Add(q[2], cyan),
                     patches.Add(q[3], cyan)});
  }
  impl_->overlay.Set(lines.Build());
  impl_->overlay_patches.Set(patches.Build());
  update();
}

void MapView::SetFrameMarker(const std::optional<Eigen::Vector3d>& position,
                             const Eigen::Vector3d& forward) {
  impl_->marker_at = position;
  impl_->marker_forward = forward;
  impl_->RebuildFrameMarker();
  update();
}

std::optional<Eigen::Vector3d> MapView::frame_marker() const { return impl_->marker_at; }

void MapView::SetCoverage(const MapCoverage& coverage) {
  impl_->coverage = coverage;
  impl_->RebuildCoverage();
  impl_->ApplyVisibility();
  update();
}

const MapCoverage& MapView::coverage() const { return impl_->coverage; }

void MapView::SetCoverageVisible(bool visible) {
  impl_->coverage_visible = visible;
  impl_->ApplyVisibility();
  update();
}

bool MapView::IsCoverageVisible() const { return impl_->coverage_visible; }

QWidget* MapView::coverage_legend() const { return impl_->legend; }

void MapView::SetMeasureMode(bool on) {
  Impl& d = *impl_;
  d.measure_mode = on;
  d.measure_from.reset();
  d.measure_to.reset();
  d.measure_done = false;
  d.RebuildMeasure();
  d.ApplyVisibility();
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
  update();
}

bool MapView::IsMeasureMode() const { return impl_->measure_mode; }

void MapView::SetSelectedLocation(int route_id, int location_index) {
  impl_->selected_route = route_id;
  impl_->selected_location = location_index;
  impl_->RebuildRoutes();
  impl_->ApplyVisibility();
  update();
}

void MapView::SetSelection(int route_id, int vertex_index) {
  if (impl_->highlight_route == route_id && impl_->highlight_vertex == vertex_index) return;
  impl_->highlight_route = route_id;
  impl_->highlight_vertex = route_id < 0 ? -1 : vertex_index;
  impl_->RebuildRoutes();
  impl_->ApplyVisibility();
  update();
}

int MapView::selected_route() const { return impl_->highlight_route; }

int MapView::selected_vertex() const { return impl_->highlight_vertex; }

void MapView::SetBackground(const Rgb& color) {
  impl_->renderer->GradientBackgroundOff();
  impl_->renderer->SetBackground(color.r, color.g, color.b);
  update();
}

void MapView::SetGridSpacing(double metres) {
  impl_->grid_spacing = std::max(0.01, metres);
  impl_->RebuildGrid();
  update();
}

double MapView::grid_spacing() const { return impl_->grid_spacing; }

void MapView::SetTopView(bool top) {
  impl_->top_view = top;
  impl_->Fit();
  impl_->ApplyVisibility();
  update();
}

bool MapView::IsTopView() const { return impl_->top_view; }

void MapView::FitAll() {
  impl_->Fit();
  update();
}

void MapView::Zoom(double factor) {
  impl_->ZoomAbout(factor, QPointF(width() / 2.0, height() / 2.0));
  update();
}

void MapView::SetDrawMode(bool on) {
  impl_->draw_mode = on;
  setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
}

bool MapView::IsDrawMode() const { return impl_->draw_mode; }

QImage MapView::Snapshot() {
  QImage image = grabFramebuffer();
  QPainter painter(&image);
  const double scale = image.width() / std::max(1.0, static_cast<double>(width()));
  painter.scale(scale, scale);
  for (QWidget* child : findChildren<QWidget*>(Qt::FindDirectChildrenOnly)) {
    if (child->isVisible()) painter.drawImage(child->pos(), child->grab().toImage());
  }
  return image;
}

void MapView::initializeGL() {
  vtkGenericOpenGLRenderWindow* w = impl_->window;
  w->SetOwnContext(false);
  w->SetFrameBlitModeToBlitToCurrent();
  w->SetMultiSamples(0);
  w->SetIsCurrent(true);
  w->InitializeFromCurrentContext();
  // VTK asks for the context whenever it allocates textures, including inside paintGL.
  // QOpenGLWidget::makeCurrent() also rebinds the widget's framebuffer, which would make VTK
  // attach its own render targets to Qt's framebuffer; so only switch when another context
  // is current (for example when VTK releases resources outside paintGL).
  vtkNew<vtkCallbackCommand> make_current;
  make_current->SetClientData(this);
  make_current->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    auto* self = static_cast<MapView*>(client);
    if (!IsWidgetContextCurrent(self)) self->makeCurrent();
  });
  w->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current);
  vtkNew<vtkCallbackCommand> is_current;
  is_current->SetClientData(this);
  is_current->SetCallback([](vtkObject*, unsigned long, void* client, void* call_data) {
    auto* self = static_cast<MapView*>(client);
    *static_cast<bool*>(call_data) = IsWidgetContextCurrent(self);
  });
  w->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current);
  impl_->initialized = true;
  const int wpx = impl_->WidthPx(), hpx = impl_->HeightPx();
  w->SetSize(wpx, hpx);
  impl_->interactor->UpdateSize(wpx, hpx);
  impl_->interactor->Initialize();
}

void MapView::resizeGL(int, int) {
  const int wpx = impl_->WidthPx(), hpx = impl_->HeightPx();
  impl_->window->SetSize(wpx, hpx);
  impl_->interactor->UpdateSize(wpx, hpx);
  impl_->points.actor->GetProperty()->SetPointSize(
      static_cast<float>(impl_->point_size * impl_->Dpr()));
  if (impl_->auto_fit) impl_->Fit();
}

void MapView::paintGL() {
  vtkGenericOpenGLRenderWindow* w = impl_->window;
  const int wpx = impl_->WidthPx(), hpx = impl_->HeightPx();
  if (w->GetSize()[0] != wpx || w->GetSize()[1] != hpx) w->SetSize(wpx, hpx);
  impl_->UpdateScaleBar();
  impl_->SyncAxesCamera();
  impl_->DeclutterLabels();
  impl_->renderer->ResetCameraClippingRange();
  vtkOpenGLState* state = w->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthFunc(GL_LEQUAL);
  w->SetReadyForRendering(true);
  w->Render();
  w->SetReadyForRendering(false);
  state->Pop();
}

void MapView::resizeEvent(QResizeEvent* event) {
  QOpenGLWidget::resizeEvent(event);
  impl_->PlaceLegend();
}

}  // namespace viewseq::widgets
