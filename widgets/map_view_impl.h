#pragma once

// The map view's private parts, shared by its files (map_view*.cc) and by no one else:
// MapView::Impl, the polydata builder and the layer actor. Include it first: it brings
// <vtk_glew.h> before any Qt GL header.
#include <vtk_glew.h>
// clang-format off
#include "widgets/map_view.h"
// clang-format on

#include <QKeyEvent>
#include <QLinearGradient>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkAxesActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

namespace viewseq::widgets {

// Builds polydata incrementally: points with colours, and vertex / line / polygon cells.
class PolyBuilder {
 public:
  PolyBuilder() {
    colors_->SetNumberOfComponents(3);
    colors_->SetName("colors");
  }
  vtkIdType Add(const Eigen::Vector3d& p, const Rgb& c) {
    colors_->InsertNextTuple3(std::clamp(c.r, 0.0, 1.0) * 255, std::clamp(c.g, 0.0, 1.0) * 255,
                              std::clamp(c.b, 0.0, 1.0) * 255);
    return points_->InsertNextPoint(p.x(), p.y(), p.z());
  }
  void Vertex(vtkIdType a) { verts_->InsertNextCell(1, &a); }
  void Line(vtkIdType a, vtkIdType b) {
    vtkIdType ids[2] = {a, b};
    lines_->InsertNextCell(2, ids);
  }
  void Polyline(const std::vector<vtkIdType>& ids) {
    if (ids.size() >= 2) lines_->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  void Polygon(std::initializer_list<vtkIdType> ids) {
    std::vector<vtkIdType> v(ids);
    polys_->InsertNextCell(static_cast<vtkIdType>(v.size()), v.data());
  }
  vtkSmartPointer<vtkPolyData> Build() {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points_);
    poly->SetVerts(verts_);
    poly->SetLines(lines_);
    poly->SetPolys(polys_);
    poly->GetPointData()->SetScalars(colors_);
    return poly;
  }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> verts_, lines_, polys_;
  vtkNew<vtkUnsignedCharArray> colors_;
};

// An actor drawing polydata with per-point colours.
struct Layer3d {
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  Layer3d() {
    mapper->SetScalarModeToUsePointData();
    mapper->SetColorModeToDirectScalars();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLighting(false);
  }
  void Set(vtkPolyData* poly) { mapper->SetInputData(poly); }
};

// The colour at t in [0, 1] of a ramp through evenly spaced stops.
template <std::size_t N>
Rgb RampColor(const std::array<Rgb, N>& stops, double t) {
  const double s = std::clamp(t, 0.0, 1.0) * (N - 1);
  const int i = std::min(static_cast<int>(N) - 2, static_cast<int>(s));
  const double f = s - i;
  return {stops[i].r + f * (stops[i + 1].r - stops[i].r),
          stops[i].g + f * (stops[i + 1].g - stops[i].g),
          stops[i].b + f * (stops[i + 1].b - stops[i].b)};
}

inline Rgb HeightColor(double t) {
  // A perceptually ordered ramp (dark blue, teal, yellow).
  return RampColor(std::array<Rgb, 4>{Rgb{0.18, 0.2, 0.55}, Rgb{0.13, 0.57, 0.55},
                                      Rgb{0.55, 0.8, 0.3}, Rgb{0.99, 0.9, 0.14}},
                   t);
}

inline Eigen::Vector3d Flat(const Eigen::Vector2d& v, double z = 0) { return {v.x(), v.y(), z}; }

inline QColor ToQColor(const Rgb& c) { return QColor::fromRgbF(c.r, c.g, c.b); }

// The coverage overlay's legend: the colour ramp from poor to good and the flag marker.
class CoverageLegend : public QWidget {
 public:
  explicit CoverageLegend(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAccessibleName(MapView::tr("Coverage legend"));
    setFixedSize(230, 74);
  }

 protected:
  void paintEvent(QPaintEvent*) override;
};

struct MapView::Impl {
  MapView* self = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkRenderer> axes_renderer;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  vtkNew<vtkAxesActor> axes;
  bool initialized = false;

  MapScene scene;
  std::array<bool, kMapLayerCount> visible{};
  PointColoring coloring = PointColoring::kHeight;
  double point_size = 3;
  double grid_spacing = 5;
  int selected_route = -1, selected_location = -1;
  int highlight_route = -1, highlight_vertex = -1;  // SetSelection
  bool top_view = true;
  bool draw_mode = false;
  // Until the user moves the camera, a resize fits the scene again (the first fit happens
  // before the window has its final size).
  bool auto_fit = true;
  Eigen::Vector3d bounds_min = -Eigen::Vector3d::Ones(), bounds_max = Eigen::Vector3d::Ones();

  Layer3d points, estimated, truth, cameras, boxes, trees, routes, handles, locations, selection,
      grid, overlay, overlay_patches, route_highlight, handle_highlight, coverage_cells,
      coverage_flags, measure_line, frame_marker;
  std::optional<Eigen::Vector3d> marker_at;  // SetFrameMarker
  Eigen::Vector3d marker_forward = Eigen::Vector3d::UnitX();
  MapCoverage coverage;
  bool coverage_visible = false;
  CoverageLegend* legend = nullptr;
  bool measure_mode = false;
  std::optional<Eigen::Vector2d> measure_from, measure_to;
  bool measure_done = false;
  std::vector<vtkSmartPointer<vtkTextActor>> labels;
  // Per label: where it is anchored in the world, its text length, whether it is the
  // selected location's (kept first when labels collide).
  struct LabelPlace {
    Eigen::Vector3d at;
    int characters = 0;
    bool selected = false;
    int route = 0;                 // index of its route in the scene
    std::array<double, 4> rect{};  // where it was drawn (display pixels), when shown
  };
  std::vector<LabelPlace> label_places;
  vtkNew<vtkPolyDataMapper2D> scale_mapper;
  vtkNew<vtkActor2D> scale_actor;
  vtkNew<vtkTextActor> scale_text;

  // Mouse state.
  enum class Drag { kNone, kPan, kVertex, kLocation, kOrbit } drag = Drag::kNone;
  QPoint press_pos, last_pos;
  int drag_route = -1, drag_vertex = -1, drag_location = -1;
  bool moved = false;

  double Dpr() const { return self->devicePixelRatioF(); }
  int WidthPx() const { return std::max(1, static_cast<int>(std::lround(self->width() * Dpr()))); }
  int HeightPx() const {
    return std::max(1, static_cast<int>(std::lround(self->height() * Dpr())));
  }
  // Logical widget position to VTK display coordinates (device pixels, y up).
  Eigen::Vector2d ToDisplay(const QPointF& logical) const {
    return {logical.x() * Dpr(), HeightPx() - 1 - logical.y() * Dpr()};
  }
  double Extent() const { return std::max(1.0, (bounds_max - bounds_min).head<2>().norm()); }

  // Building the layers (map_view_layers.cc).
  // The renderers and the interactor, then the layers' actors in drawing order with their
  // styles and the scale bar.
  void Setup();
  void AddLayerActors();
  void AddScaleBar();
  void RebuildPoints();
  // Everything but the overlays: points, the trajectories (the ground truth dashed in
  // geometry), camera glyphs, the world's boxes and trees, the grid and the routes.
  void RebuildStatic();
  void RebuildTrajectories();
  void RebuildCameras();
  void RebuildWorld();
  void RebuildGrid();
  double ArrowSize() const { return std::clamp(Extent() / 60, 0.3, 3.0); }
  void AddArrow(PolyBuilder& b, const Eigen::Vector3d& p, double heading, double size,
                const Rgb& c);
  void RebuildRoutes();
  void RebuildCoverage();
  void RebuildMeasure();
  // The time scrubber's frame: a large cyan arrow in a ring, over everything.
  void RebuildFrameMarker();
  void ApplyVisibility();

  // The coverage legend in the view's corner (map_view_legend.cc).
  void PlaceLegend();

  // Location labels (map_view_labels.cc).
  // Hides location labels that would overlap a label already shown or a keyframe glyph (at
  // low zoom a route's labels would pile up into an unreadable block). The selected
  // location's label is placed first, then every route's first label that fits (so that each
  // route keeps a name on the map even beside a parallel one), then the others in order.
  // Runs before every render, so zooming in brings them back.
  void DeclutterLabels();
  // Places label i unless it collides with `taken` (or `force`); records its rectangle.
  bool PlaceLabel(std::size_t i, bool force, std::vector<std::array<double, 4>>* taken);

  // The camera (map_view_camera.cc).
  void Fit();
  void UpdateScaleBar();
  void SyncAxesCamera();
  void Pan(const QPoint& from, const QPoint& to);
  void ZoomAbout(double factor, const QPointF& logical);
  void ForwardToInteractor(QMouseEvent* event, unsigned long vtk_event);

  // Projection and picking (map_view_picking.cc).
  std::optional<Eigen::Vector2d> WorldToDisplay(const Eigen::Vector3d& p) const;
  std::optional<Eigen::Vector2d> Ground(const Eigen::Vector2d& display) const;
  MapPick Pick(const Eigen::Vector2d& display) const;
};

}  // namespace viewseq::widgets
