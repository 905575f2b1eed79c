// VTK's GL loader must come before any Qt GL header.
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

// In gl_context_util.cc, which does not see GLEW (QOpenGLContext refuses to follow it).
bool IsWidgetContextCurrent(const QOpenGLWidget* widget);

namespace {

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

Rgb HeightColor(double t) {
  // A perceptually ordered ramp (dark blue, teal, yellow).
  return RampColor(std::array<Rgb, 4>{Rgb{0.18, 0.2, 0.55}, Rgb{0.13, 0.57, 0.55},
                                      Rgb{0.55, 0.8, 0.3}, Rgb{0.99, 0.9, 0.14}},
                   t);
}

Eigen::Vector3d Flat(const Eigen::Vector2d& v, double z = 0) { return {v.x(), v.y(), z}; }

QColor ToQColor(const Rgb& c) { return QColor::fromRgbF(c.r, c.g, c.b); }

// The coverage overlay's legend: the colour ramp from poor to good and the flag marker.
class CoverageLegend : public QWidget {
 public:
  explicit CoverageLegend(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAccessibleName(MapView::tr("Coverage legend"));
    setFixedSize(230, 74);
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(20, 22, 26, 210));
    p.drawRoundedRect(rect(), 6, 6);
    p.setPen(QColor(240, 240, 240));
    QFont f = font();
    f.setBold(true);
    p.setFont(f);
    p.drawText(QRect(10, 4, width() - 20, 18), Qt::AlignLeft | Qt::AlignVCenter,
               MapView::tr("Predicted view coverage"));
    p.setFont(font());
    const QRect bar(10, 26, width() - 20, 12);
    QLinearGradient g(bar.topLeft(), bar.topRight());
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0})
      g.setColorAt(t, ToQColor(MapView::CoverageColor(t)));
    p.fillRect(bar, g);
    p.drawText(QRect(10, 40, width() / 2, 14), Qt::AlignLeft | Qt::AlignVCenter,
               MapView::tr("poor"));
    p.drawText(QRect(width() / 2, 40, width() / 2 - 10, 14), Qt::AlignRight | Qt::AlignVCenter,
               MapView::tr("good"));
    p.setPen(QPen(QColor(235, 40, 40), 2.5));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(QPoint(17, 63), 5, 5);
    p.setPen(QColor(240, 240, 240));
    p.drawText(QRect(28, 56, width() - 38, 14), Qt::AlignLeft | Qt::AlignVCenter,
               MapView::tr("route leaves the covered area"));
  }
};

}  // namespace

Rgb MapView::CoverageColor(double t) {
  return RampColor(
      std::array<Rgb, 3>{Rgb{0.62, 0.17, 0.15}, Rgb{0.7, 0.56, 0.2}, Rgb{0.2, 0.55, 0.28}}, t);
}

QString MapPick::Describe() const {
  const QString where = QStringLiteral("(%1, %2, %3) m")
                            .arg(position.x(), 0, 'f', 2)
                            .arg(position.y(), 0, 'f', 2)
                            .arg(position.z(), 0, 'f', 2);
  switch (kind) {
    case Kind::kNothing:
      return MapView::tr("Nothing picked");
    case Kind::kPoint:
      return MapView::tr("Map point %1 at %2").arg(index).arg(where);
    case Kind::kCamera:
      return MapView::tr("Keyframe %1 at %2").arg(id).arg(where);
    case Kind::kLocation:
      return MapView::tr("Location %1 of route %2 at %3").arg(id).arg(route_id).arg(where);
    case Kind::kRouteVertex:
      return MapView::tr("Vertex %1 of route %2 at %3").arg(index).arg(route_id).arg(where);
    case Kind::kRouteSegment:
      return MapView::tr("Segment %1 of route %2 at %3").arg(index).arg(route_id).arg(where);
    case Kind::kGround:
      return MapView::tr("Ground at %1").arg(where);
  }
  return {};
}

QString MapPick::Describe(const QString& route_name, const QString& location_name) const {
  const QString where =
      QStringLiteral("(%1, %2) m").arg(position.x(), 0, 'f', 2).arg(position.y(), 0, 'f', 2);
  switch (kind) {
    case Kind::kLocation:
      return MapView::tr("Location %1 of route %2 at %3").arg(location_name, route_name, where);
    case Kind::kRouteVertex:
      return MapView::tr("Vertex %1 of route %2 at %3").arg(index + 1).arg(route_name, where);
    case Kind::kRouteSegment:
      return MapView::tr("Route %1 at %2").arg(route_name, where);
    default:
      return Describe();
  }
}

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

  void Setup() {
    window->AddRenderer(renderer);
    axes_renderer->SetViewport(0.0, 0.0, 0.14, 0.2);
    axes_renderer->SetLayer(1);
    axes_renderer->InteractiveOff();
    axes_renderer->AddActor(axes);
    axes->SetShaftTypeToLine();
    axes->SetTotalLength(1, 1, 1);
    axes->SetXAxisLabelText("E");
    axes->SetYAxisLabelText("N");
    axes->SetZAxisLabelText("Up");
    window->SetNumberOfLayers(2);
    window->AddRenderer(axes_renderer);
    renderer->SetBackground(0.13, 0.15, 0.18);
    renderer->SetBackground2(0.24, 0.27, 0.32);
    // VTK clears with alpha 0 by default; Qt composes the widget's framebuffer with its alpha,
    // so a transparent background would show the window behind it instead of the map.
    renderer->SetBackgroundAlpha(1.0);
    renderer->GradientBackgroundOn();
    interactor->SetRenderWindow(window);
    interactor->SetInteractorStyle(style);
    interactor->EnableRenderOff();
    visible.fill(true);

    // The coverage first: it lies on the ground under everything else.
    for (Layer3d* l : {&coverage_cells, &coverage_flags}) renderer->AddActor(l->actor);
    // Opaque, in colours muted towards the background: on the ground under everything, and
    // translucent cells would be blended with the translucent buildings unpredictably.
    coverage_cells.actor->PickableOff();
    coverage_flags.actor->GetProperty()->SetLineWidth(3);
    coverage_flags.actor->PickableOff();
    coverage_cells.Set(PolyBuilder().Build());
    coverage_flags.Set(PolyBuilder().Build());
    for (Layer3d* l : {&points, &estimated, &truth, &cameras, &boxes, &trees, &routes,
                       &route_highlight, &handles, &handle_highlight, &locations, &selection, &grid,
                       &overlay_patches, &overlay, &measure_line, &frame_marker}) {
      renderer->AddActor(l->actor);
    }
    frame_marker.Set(PolyBuilder().Build());
    frame_marker.actor->GetProperty()->SetLineWidth(3);
    frame_marker.actor->PickableOff();
    measure_line.Set(PolyBuilder().Build());
    measure_line.actor->GetProperty()->SetLineWidth(2.5);
    measure_line.actor->GetProperty()->SetPointSize(8);
    measure_line.actor->PickableOff();
    overlay.Set(PolyBuilder().Build());
    overlay_patches.Set(PolyBuilder().Build());
    estimated.actor->GetProperty()->SetLineWidth(2.5);
    truth.actor->GetProperty()->SetLineWidth(2);
    cameras.actor->GetProperty()->SetLineWidth(1.5);
    routes.actor->GetProperty()->SetLineWidth(3);
    handles.actor->GetProperty()->SetPointSize(9);
    handles.actor->GetProperty()->SetRenderPointsAsSpheres(false);
    route_highlight.actor->GetProperty()->SetLineWidth(7);
    route_highlight.actor->PickableOff();
    handle_highlight.actor->GetProperty()->SetPointSize(14);
    handle_highlight.actor->PickableOff();
    boxes.actor->GetProperty()->SetOpacity(0.45);
    boxes.actor->GetProperty()->SetLighting(true);
    boxes.actor->GetProperty()->SetAmbient(0.5);
    boxes.actor->GetProperty()->SetDiffuse(0.6);
    trees.actor->GetProperty()->SetOpacity(0.85);
    trees.actor->GetProperty()->SetLighting(true);
    trees.actor->GetProperty()->SetAmbient(0.5);
    grid.actor->GetProperty()->SetOpacity(0.35);
    overlay.actor->GetProperty()->SetLineWidth(2.5);
    overlay.actor->GetProperty()->SetPointSize(7);
    overlay.actor->PickableOff();
    overlay_patches.actor->GetProperty()->SetOpacity(0.4);
    overlay_patches.actor->PickableOff();
    grid.actor->PickableOff();

    scale_mapper->SetColorModeToDirectScalars();
    scale_actor->SetMapper(scale_mapper);
    scale_actor->GetProperty()->SetLineWidth(2);
    scale_actor->GetProperty()->SetColor(1, 1, 1);
    renderer->AddActor2D(scale_actor);
    scale_text->GetTextProperty()->SetFontSize(13);
    scale_text->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
    renderer->AddActor2D(scale_text);
  }

  void RebuildPoints() {
    PolyBuilder b;
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    int omax = 1;
    for (const ScenePoint& p : scene.points) {
      zmin = std::min(zmin, p.position.z());
      zmax = std::max(zmax, p.position.z());
      omax = std::max(omax, p.observations);
    }
    const double zspan = std::max(1e-6, zmax - zmin);
    for (const ScenePoint& p : scene.points) {
      Rgb c = p.color;
      if (coloring == PointColoring::kHeight) c = HeightColor((p.position.z() - zmin) / zspan);
      if (coloring == PointColoring::kObservations) {
        c = HeightColor(std::log1p(p.observations) / std::log1p(omax));
      }
      b.Vertex(b.Add(p.position, c));
    }
    points.Set(b.Build());
    points.actor->GetProperty()->SetPointSize(static_cast<float>(point_size * Dpr()));
  }

  void RebuildStatic() {
    RebuildPoints();
    {
      PolyBuilder b;
      std::vector<vtkIdType> ids;
      for (const Eigen::Vector3d& p : scene.estimated_trajectory) {
        ids.push_back(b.Add(p, Rgb{0.2, 0.55, 1.0}));
      }
      b.Polyline(ids);
      estimated.Set(b.Build());
    }
    {
      // Dashes in geometry, so they keep their length in metres under zoom.
      PolyBuilder b;
      // Solid when it is the only trajectory (a dataset without a map).
      const double dash = scene.estimated_trajectory.empty() ? 1e30 : Extent() / 150;
      const auto& t = scene.truth_trajectory;
      const Rgb c{0.65, 0.95, 0.55};
      bool on = true;
      double left = dash;
      for (std::size_t i = 1; i < t.size(); ++i) {
        Eigen::Vector3d a = t[i - 1];
        const Eigen::Vector3d end = t[i];
        double seg = (end - a).norm();
        while (seg > 1e-12) {
          const double step = std::min(seg, left);
          const Eigen::Vector3d next = a + (end - a) * (step / seg);
          if (on) b.Line(b.Add(a, c), b.Add(next, c));
          a = next;
          seg -= step;
          left -= step;
          if (left <= 1e-12) {
            on = !on;
            left = dash;
          }
        }
      }
      truth.Set(b.Build());
    }
    {
      PolyBuilder b;
      const double s = std::clamp(Extent() / 80, 0.05, 2.0);
      const Rgb c{1.0, 0.85, 0.3};
      // A dense sequence (a keyframe every 0.3 m) would pile glyphs into one band that hides
      // both trajectories: a glyph is drawn only two glyph lengths from the last one drawn.
      std::optional<Eigen::Vector3d> last_drawn;
      for (const SceneCamera& cam : scene.cameras) {
        if (last_drawn && (cam.position - *last_drawn).norm() < 2 * s) continue;
        last_drawn = cam.position;
        const Eigen::Vector3d f = cam.forward.normalized();
        Eigen::Vector3d right = f.cross(cam.up);
        if (right.norm() < 1e-9) right = f.unitOrthogonal();
        right.normalize();
        const Eigen::Vector3d up = right.cross(f);
        const vtkIdType o = b.Add(cam.position, c);
        std::array<vtkIdType, 4> corner{};
        const std::array<std::array<double, 2>, 4> k = {
            {{-1, -0.7}, {1, -0.7}, {1, 0.7}, {-1, 0.7}}};
        for (int i = 0; i < 4; ++i) {
          corner[i] =
              b.Add(cam.position + s * (1.2 * f + 0.6 * k[i][0] * right + 0.6 * k[i][1] * up), c);
          b.Line(o, corner[i]);
        }
        b.Polyline({corner[0], corner[1], corner[2], corner[3], corner[0]});
      }
      cameras.Set(b.Build());
    }
    {
      PolyBuilder b;
      for (const SceneBox& box : scene.boxes) {
        std::array<vtkIdType, 8> v{};
        for (int i = 0; i < 8; ++i) {
          v[i] = b.Add({(i & 1) ? box.max.x() : box.min.x(), (i & 2) ? box.max.y() : box.min.y(),
                        (i & 4) ? box.max.z() : box.min.z()},
                       box.color);
        }
        b.Polygon({v[0], v[2], v[3], v[1]});
        b.Polygon({v[4], v[5], v[7], v[6]});
        b.Polygon({v[0], v[1], v[5], v[4]});
        b.Polygon({v[2], v[6], v[7], v[3]});
        b.Polygon({v[0], v[4], v[6], v[2]});
        b.Polygon({v[1], v[3], v[7], v[5]});
      }
      boxes.Set(b.Build());
    }
    {
      // Trees: an octagonal trunk line and a crown made of three crossed octagons.
      PolyBuilder b;
      const Rgb trunk{0.45, 0.3, 0.18}, crown{0.25, 0.62, 0.25};
      for (const SceneTree& t : scene.trees) {
        b.Line(b.Add(t.base, trunk),
               b.Add(t.base + Eigen::Vector3d(0, 0, t.trunk_height_m), trunk));
        const Eigen::Vector3d centre =
            t.base + Eigen::Vector3d(0, 0, t.trunk_height_m + t.crown_radius_m);
        constexpr int kSides = 10;
        for (int plane = 0; plane < 3; ++plane) {
          const vtkIdType c = b.Add(centre, crown);
          std::vector<vtkIdType> ring;
          for (int i = 0; i < kSides; ++i) {
            const double a = 2 * 3.14159265358979 * i / kSides;
            Eigen::Vector3d d(std::cos(a), std::sin(a), 0);

            if (plane == 1) d = {std::cos(a), 0, std::sin(a)};
            if (plane == 2) d = {0, std::cos(a), std::sin(a)};
            ring.push_back(b.Add(centre + t.crown_radius_m * d, crown));
          }
          for (int i = 0; i < kSides; ++i) b.Polygon({c, ring[i], ring[(i + 1) % kSides]});
        }
      }
      trees.Set(b.Build());
    }
    RebuildGrid();
    RebuildRoutes();
  }

  void RebuildGrid() {
    PolyBuilder b;
    const double step = std::max(0.01, grid_spacing);
    const double margin = Extent() * 0.15;
    const double x0 = std::floor((bounds_min.x() - margin) / step) * step;
    const double x1 = std::ceil((bounds_max.x() + margin) / step) * step;
    const double y0 = std::floor((bounds_min.y() - margin) / step) * step;
    const double y1 = std::ceil((bounds_max.y() + margin) / step) * step;
    const double z = std::min(0.0, bounds_min.z()) - 0.01;
    const int nx = static_cast<int>(std::lround((x1 - x0) / step));
    const int ny = static_cast<int>(std::lround((y1 - y0) / step));
    if (nx <= 2000 && ny <= 2000) {
      const Rgb minor{0.55, 0.6, 0.65}, major{0.8, 0.85, 0.9};
      for (int i = 0; i <= nx; ++i) {
        const double x = x0 + i * step;
        const Rgb& c = (std::lround(x / step) % 10 == 0) ? major : minor;
        b.Line(b.Add({x, y0, z}, c), b.Add({x, y1, z}, c));
      }
      for (int j = 0; j <= ny; ++j) {
        const double y = y0 + j * step;
        const Rgb& c = (std::lround(y / step) % 10 == 0) ? major : minor;
        b.Line(b.Add({x0, y, z}, c), b.Add({x1, y, z}, c));
      }
    }
    grid.Set(b.Build());
  }

  double ArrowSize() const { return std::clamp(Extent() / 60, 0.3, 3.0); }

  void AddArrow(PolyBuilder& b, const Eigen::Vector3d& p, double heading, double size,
                const Rgb& c) {
    const Eigen::Vector3d f(std::cos(heading), std::sin(heading), 0);
    const Eigen::Vector3d l(-f.y(), f.x(), 0);
    const Eigen::Vector3d base = p + Eigen::Vector3d(0, 0, 0.05);
    b.Polygon({b.Add(base + f * size, c), b.Add(base - f * 0.4 * size + l * 0.5 * size, c),
               b.Add(base - f * 0.15 * size, c), b.Add(base - f * 0.4 * size - l * 0.5 * size, c)});
  }

  void RebuildRoutes() {
    PolyBuilder lines, handle_builder, arrows, selected, highlight, handle_marks;
    for (vtkSmartPointer<vtkTextActor>& label : labels) renderer->RemoveActor2D(label);
    labels.clear();
    label_places.clear();
    const double size = ArrowSize();
    for (const SceneRoute& route : scene.routes) {
      std::vector<vtkIdType> ids;
      for (const Eigen::Vector2d& v : route.vertices) {
        ids.push_back(lines.Add(Flat(v, 0.03), route.color));
      }
      lines.Polyline(ids);
      const bool highlighted = route.id == highlight_route;
      if (highlighted) {
        // A wide pale band under the route's own colour.
        std::vector<vtkIdType> band;
        for (const Eigen::Vector2d& v : route.vertices) {
          band.push_back(highlight.Add(Flat(v, 0.02), Rgb{1.0, 1.0, 0.85}));
        }
        highlight.Polyline(band);
      }
      if (route.editable) {
        for (std::size_t i = 0; i < route.vertices.size(); ++i) {
          const Eigen::Vector3d at = Flat(route.vertices[i], 0.06);
          if (highlighted) {
            const bool is_vertex = static_cast<int>(i) == highlight_vertex;
            handle_marks.Vertex(
                handle_marks.Add(at, is_vertex ? Rgb{1.0, 0.15, 0.15}
                                               : Rgb{route.color.r, route.color.g, route.color.b}));
          }
          handle_builder.Vertex(handle_builder.Add(at, Rgb{1, 1, 1}));
        }
      }
      for (std::size_t i = 0; i < route.locations.size(); ++i) {
        const SceneLocation& loc = route.locations[i];
        const bool is_selected =
            route.id == selected_route && static_cast<int>(i) == selected_location;
        AddArrow(is_selected ? selected : arrows, loc.position, loc.heading_rad,
                 is_selected ? size * 1.6 : size,
                 is_selected ? Rgb{1, 0.2, 0.2} : Rgb{0.98, 0.95, 0.75});
        auto label = vtkSmartPointer<vtkTextActor>::New();
        label->SetInput(loc.name.empty() ? std::to_string(loc.id).c_str() : loc.name.c_str());
        label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
        const Eigen::Vector3d left(-std::sin(loc.heading_rad), std::cos(loc.heading_rad), 0);
        const Eigen::Vector3d at = loc.position + left * size * 0.9;
        label->GetPositionCoordinate()->SetValue(at.x(), at.y(), at.z() + 0.1);
        label->GetTextProperty()->SetFontSize(12);
        label->GetTextProperty()->SetColor(1, 1, 0.85);
        label->GetTextProperty()->SetBold(is_selected);
        label->SetVisibility(visible[static_cast<int>(MapLayer::kLocations)]);
        label->PickableOff();
        renderer->AddActor2D(label);
        labels.push_back(label);
        label_places.push_back({at, static_cast<int>(loc.name.empty() ? 2 : loc.name.size()),
                                is_selected, static_cast<int>(&route - scene.routes.data())});
      }
    }
    routes.Set(lines.Build());
    route_highlight.Set(highlight.Build());
    handle_highlight.Set(handle_marks.Build());
    handles.Set(handle_builder.Build());
    locations.Set(arrows.Build());
    selection.Set(selected.Build());
  }

  // Hides location labels that would overlap a label already shown or a keyframe glyph (at
  // low zoom a route's labels would pile up into an unreadable block). The selected
  // location's label is placed first, then every route's first label that fits (so that each
  // route keeps a name on the map even beside a parallel one), then the others in order.
  // Runs before every render, so zooming in brings them back.
  void DeclutterLabels() {
    if (labels.empty()) return;
    const double dpr = Dpr();
    std::vector<std::array<double, 4>> taken;  // x0, y0, x1, y1 in display pixels
    if (visible[static_cast<int>(MapLayer::kCameras)]) {
      for (const SceneCamera& c : scene.cameras) {
        const auto d = WorldToDisplay(c.position);
        if (d)
          taken.push_back({d->x() - 3 * dpr, d->y() - 3 * dpr, d->x() + 3 * dpr, d->y() + 3 * dpr});
      }
    }
    std::vector<char> shown(labels.size(), 0);
    if (visible[static_cast<int>(MapLayer::kLocations)]) {
      for (std::size_t i = 0; i < labels.size(); ++i) {
        if (label_places[i].selected) shown[i] = PlaceLabel(i, /*force=*/true, &taken);
      }
      std::vector<char> named(scene.routes.size(), 0);
      for (std::size_t i = 0; i < labels.size(); ++i) {
        if (shown[i]) named[label_places[i].route] = 1;
      }
      for (std::size_t i = 0; i < labels.size(); ++i) {
        if (named[label_places[i].route] || shown[i]) continue;
        shown[i] = PlaceLabel(i, false, &taken);
        named[label_places[i].route] = shown[i];
      }
      for (std::size_t i = 0; i < labels.size(); ++i) {
        if (!shown[i]) shown[i] = PlaceLabel(i, false, &taken);
      }
    }
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i]->SetVisibility(shown[i] != 0);
  }

  // Places label i unless it collides with `taken` (or `force`); records its rectangle.
  bool PlaceLabel(std::size_t i, bool force, std::vector<std::array<double, 4>>* taken) {
    const auto d = WorldToDisplay(label_places[i].at);
    if (!d) return false;
    const double dpr = Dpr();
    const std::array<double, 4> r = {
        d->x(), d->y(), d->x() + 7.5 * dpr * label_places[i].characters, d->y() + 14 * dpr};
    for (const auto& t : *taken) {
      if (!force && r[0] < t[2] && t[0] < r[2] && r[1] < t[3] && t[1] < r[3]) return false;
    }
    taken->push_back(r);
    label_places[i].rect = r;
    return true;
  }

  void RebuildCoverage() {
    PolyBuilder cells, flags;
    const MapCoverage& c = coverage;
    const double z = c.ground_z - 0.05;
    const double h = c.cell_m / 2;
    for (int r = 0; r < c.rows; ++r) {
      for (int col = 0; col < c.cols; ++col) {
        const float v = c.score[static_cast<std::size_t>(r) * c.cols + col];
        if (!std::isfinite(v)) continue;
        const Rgb colour = CoverageColor(v / std::max(1e-9, c.full_score));
        const Eigen::Vector2d m = c.origin + Eigen::Vector2d(col, r) * c.cell_m;
        cells.Polygon({cells.Add({m.x() - h, m.y() - h, z}, colour),
                       cells.Add({m.x() + h, m.y() - h, z}, colour),
                       cells.Add({m.x() + h, m.y() + h, z}, colour),
                       cells.Add({m.x() - h, m.y() + h, z}, colour)});
      }
    }
    // Rings a little larger than a location arrow.
    const double radius = 1.4 * ArrowSize();
    const Rgb red{0.92, 0.16, 0.16};
    for (const Eigen::Vector2d& f : c.flags) {
      std::vector<vtkIdType> ring;
      for (int i = 0; i <= 24; ++i) {
        const double a = 2 * 3.14159265358979 * i / 24;
        ring.push_back(flags.Add(
            {f.x() + radius * std::cos(a), f.y() + radius * std::sin(a), c.ground_z + 0.08}, red));
      }
      flags.Polyline(ring);
    }
    coverage_cells.Set(cells.Build());
    coverage_flags.Set(flags.Build());
  }

  void RebuildMeasure() {
    PolyBuilder b;
    const Rgb white{1, 1, 1};
    if (measure_from) b.Vertex(b.Add(Flat(*measure_from, 0.1), white));
    if (measure_from && measure_to) {
      const vtkIdType to = b.Add(Flat(*measure_to, 0.1), white);
      b.Line(b.Add(Flat(*measure_from, 0.1), white), to);
      b.Vertex(to);
    }
    measure_line.Set(b.Build());
  }

  // The time scrubber's frame: a large cyan arrow in a ring, over everything.
  void RebuildFrameMarker() {
    PolyBuilder b;
    if (marker_at) {
      const Rgb cyan{0.1, 0.95, 1.0};
      const double size = 1.7 * ArrowSize();
      const Eigen::Vector3d at(marker_at->x(), marker_at->y(), marker_at->z() + 0.3);
      AddArrow(b, at, std::atan2(marker_forward.y(), marker_forward.x()), size, cyan);
      std::vector<vtkIdType> ring;
      for (int i = 0; i <= 32; ++i) {
        const double a = 2 * 3.14159265358979 * i / 32;
        ring.push_back(b.Add(at + 0.8 * size * Eigen::Vector3d(std::cos(a), std::sin(a), 0), cyan));
      }
      b.Polyline(ring);
    }
    frame_marker.Set(b.Build());
  }

  void PlaceLegend() {
    if (legend) legend->move(std::max(0, self->width() - legend->width() - 10), 10);
  }

  void ApplyVisibility() {
    const bool coverage_shown = coverage_visible && !coverage.empty();
    coverage_cells.actor->SetVisibility(coverage_shown);
    coverage_flags.actor->SetVisibility(coverage_shown);
    if (legend) legend->setVisible(coverage_shown);
    measure_line.actor->SetVisibility(measure_mode);
    auto vis = [&](MapLayer l) { return visible[static_cast<int>(l)]; };
    points.actor->SetVisibility(vis(MapLayer::kPoints));
    estimated.actor->SetVisibility(vis(MapLayer::kEstimatedTrajectory));
    truth.actor->SetVisibility(vis(MapLayer::kTruthTrajectory));
    cameras.actor->SetVisibility(vis(MapLayer::kCameras));
    boxes.actor->SetVisibility(vis(MapLayer::kWorld));
    trees.actor->SetVisibility(vis(MapLayer::kWorld));
    routes.actor->SetVisibility(vis(MapLayer::kRoutes));
    route_highlight.actor->SetVisibility(vis(MapLayer::kRoutes));
    handles.actor->SetVisibility(vis(MapLayer::kRoutes));
    handle_highlight.actor->SetVisibility(vis(MapLayer::kRoutes));
    locations.actor->SetVisibility(vis(MapLayer::kLocations));
    selection.actor->SetVisibility(true);
    for (auto& label : labels) label->SetVisibility(vis(MapLayer::kLocations));
    grid.actor->SetVisibility(vis(MapLayer::kGrid));
    scale_actor->SetVisibility(vis(MapLayer::kScaleBar) && top_view);
    scale_text->SetVisibility(vis(MapLayer::kScaleBar) && top_view);
    axes_renderer->SetDraw(vis(MapLayer::kAxes));
  }

  void Fit() {
    auto_fit = true;
    vtkCamera* cam = renderer->GetActiveCamera();
    const Eigen::Vector3d centre = 0.5 * (bounds_min + bounds_max);
    const Eigen::Vector3d size = (bounds_max - bounds_min).cwiseMax(1e-3);
    const double aspect = static_cast<double>(WidthPx()) / HeightPx();
    const double half = 0.55 * std::max(size.y(), size.x() / aspect);
    const double radius = 0.5 * size.norm();
    if (top_view) {
      cam->ParallelProjectionOn();
      cam->SetFocalPoint(centre.x(), centre.y(), centre.z());
      cam->SetPosition(centre.x(), centre.y(), bounds_max.z() + 10 * radius + 10);
      cam->SetViewUp(0, 1, 0);
      cam->SetParallelScale(std::max(0.5, half));
    } else {
      cam->ParallelProjectionOff();
      cam->SetFocalPoint(centre.x(), centre.y(), centre.z());
      const double d = 2.2 * std::max(1.0, radius);
      cam->SetPosition(centre.x() - 0.35 * d, centre.y() - 0.75 * d, centre.z() + 0.6 * d);
      cam->SetViewUp(0, 0, 1);
      cam->SetViewAngle(40);
    }
    renderer->ResetCameraClippingRange();
  }

  void UpdateScaleBar() {
    if (!top_view) return;
    vtkCamera* cam = renderer->GetActiveCamera();
    const double metres_per_px = 2 * cam->GetParallelScale() / HeightPx();
    const double target = 120 * Dpr() * metres_per_px;
    double nice = std::pow(10.0, std::floor(std::log10(target)));
    for (double m : {5.0, 2.0, 1.0}) {
      if (nice * m <= target) {
        nice *= m;
        break;
      }
    }
    const double len_px = nice / metres_per_px;
    const double x0 = WidthPx() - 20 * Dpr() - len_px, y0 = 18 * Dpr(), tick = 6 * Dpr();
    PolyBuilder b;
    const Rgb w{1, 1, 1};
    b.Line(b.Add({x0, y0, 0}, w), b.Add({x0 + len_px, y0, 0}, w));
    b.Line(b.Add({x0, y0, 0}, w), b.Add({x0, y0 + tick, 0}, w));
    b.Line(b.Add({x0 + len_px, y0, 0}, w), b.Add({x0 + len_px, y0 + tick, 0}, w));
    scale_mapper->SetInputData(b.Build());
    scale_text->SetInput(nice >= 1
                             ? (std::to_string(static_cast<long>(std::lround(nice))) + " m").c_str()
                             : (std::to_string(nice).substr(0, 4) + " m").c_str());
    scale_text->SetPosition(x0, y0 + tick + 2);
    scale_text->GetTextProperty()->SetFontSize(static_cast<int>(13 * Dpr()));
  }

  void SyncAxesCamera() {
    vtkCamera* main = renderer->GetActiveCamera();
    vtkCamera* cam = axes_renderer->GetActiveCamera();
    double fp[3], pos[3], up[3];
    main->GetFocalPoint(fp);
    main->GetPosition(pos);
    main->GetViewUp(up);
    Eigen::Vector3d dir(pos[0] - fp[0], pos[1] - fp[1], pos[2] - fp[2]);
    dir.normalize();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetPosition(4 * dir.x(), 4 * dir.y(), 4 * dir.z());
    cam->SetViewUp(up);
    cam->ParallelProjectionOff();
    axes_renderer->ResetCameraClippingRange();
  }

  std::optional<Eigen::Vector2d> WorldToDisplay(const Eigen::Vector3d& p) const {
    renderer->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    renderer->WorldToDisplay();
    double d[3];
    renderer->GetDisplayPoint(d);
    if (!std::isfinite(d[0]) || !std::isfinite(d[1]) || d[2] < 0 || d[2] > 1) return std::nullopt;
    return Eigen::Vector2d(d[0], d[1]);
  }

  std::optional<Eigen::Vector2d> Ground(const Eigen::Vector2d& display) const {
    auto unproject = [&](double z) {
      renderer->SetDisplayPoint(display.x(), display.y(), z);
      renderer->DisplayToWorld();
      double w[4];
      renderer->GetWorldPoint(w);
      return Eigen::Vector3d(w[0] / w[3], w[1] / w[3], w[2] / w[3]);
    };
    const Eigen::Vector3d a = unproject(0.0), b = unproject(1.0);
    const double dz = b.z() - a.z();
    if (std::abs(dz) < 1e-12) return std::nullopt;
    const double t = -a.z() / dz;
    if (t < 0) return std::nullopt;
    const Eigen::Vector3d g = a + t * (b - a);
    return Eigen::Vector2d(g.x(), g.y());
  }

  MapPick Pick(const Eigen::Vector2d& display) const {
    MapPick best;
    double best_d = 10 * Dpr();
    auto consider = [&](const Eigen::Vector3d& p, MapPick::Kind kind, int index, int route_id,
                        int id, double bonus) {
      const auto d = WorldToDisplay(p);
      if (!d) return;
      const double dist = (*d - display).norm() - bonus;
      if (dist < best_d) {
        best_d = dist;
        best.kind = kind;
        best.index = index;
        best.route_id = route_id;
        best.id = id;
        best.position = p;
      }
    };
    auto vis = [&](MapLayer l) { return visible[static_cast<int>(l)]; };
    // Vertices and locations win ties over points: they are what a user edits.
    for (const SceneRoute& r : scene.routes) {
      if (vis(MapLayer::kRoutes) && r.editable) {
        for (std::size_t i = 0; i < r.vertices.size(); ++i) {
          consider(Flat(r.vertices[i]), MapPick::Kind::kRouteVertex, static_cast<int>(i), r.id,
                   static_cast<int>(i), 4 * Dpr());
        }
      }
      if (vis(MapLayer::kLocations)) {
        for (std::size_t i = 0; i < r.locations.size(); ++i) {
          consider(r.locations[i].position, MapPick::Kind::kLocation, static_cast<int>(i), r.id,
                   r.locations[i].id, 2 * Dpr());
        }
      }
    }
    // Keyframes before a route's line: the acquisition route runs along them, and a click on
    // a keyframe shows its image (linked browsing).
    if (vis(MapLayer::kCameras)) {
      for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
        consider(scene.cameras[i].position, MapPick::Kind::kCamera, static_cast<int>(i), -1,
                 scene.cameras[i].id, 1 * Dpr());
      }
    }
    // A route's line is picked where nothing else is near (a click on the route selects it).
    if (best.kind == MapPick::Kind::kNothing && vis(MapLayer::kRoutes)) {
      for (const SceneRoute& r : scene.routes) {
        for (std::size_t i = 1; i < r.vertices.size(); ++i) {
          const auto a = WorldToDisplay(Flat(r.vertices[i - 1]));
          const auto b = WorldToDisplay(Flat(r.vertices[i]));
          if (!a || !b) continue;
          const Eigen::Vector2d ab = *b - *a;
          const double t = ab.squaredNorm() > 0
                               ? std::clamp((display - *a).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
                               : 0.0;
          const double dist = (*a + t * ab - display).norm();
          if (dist < best_d) {
            best_d = dist;
            best.kind = MapPick::Kind::kRouteSegment;
            best.index = static_cast<int>(i) - 1;
            best.route_id = r.id;
            best.id = r.id;
            const Eigen::Vector2d g = r.vertices[i - 1] + t * (r.vertices[i] - r.vertices[i - 1]);
            best.position = Flat(g);
          }
        }
      }
      if (best.kind == MapPick::Kind::kRouteSegment) return best;
    }
    if (vis(MapLayer::kPoints)) {
      for (std::size_t i = 0; i < scene.points.size(); ++i) {
        consider(scene.points[i].position, MapPick::Kind::kPoint, static_cast<int>(i), -1,
                 static_cast<int>(i), 0);
      }
    }
    if (best.kind == MapPick::Kind::kNothing) {
      if (const auto g = Ground(display)) {
        best.kind = MapPick::Kind::kGround;
        best.position = Flat(*g);
      }
    }
    return best;
  }

  void Pan(const QPoint& from, const QPoint& to) {
    auto_fit = false;
    vtkCamera* cam = renderer->GetActiveCamera();
    const auto a = Ground(ToDisplay(from));
    const auto b = Ground(ToDisplay(to));
    Eigen::Vector3d delta;
    if (a && b) {
      delta = Flat(*a - *b);
    } else {
      const double metres_per_px = 2 * cam->GetParallelScale() / HeightPx();
      delta = Eigen::Vector3d(-(to.x() - from.x()), to.y() - from.y(), 0) * Dpr() * metres_per_px;
    }
    double fp[3], pos[3];
    cam->GetFocalPoint(fp);
    cam->GetPosition(pos);
    cam->SetFocalPoint(fp[0] + delta.x(), fp[1] + delta.y(), fp[2] + delta.z());
    cam->SetPosition(pos[0] + delta.x(), pos[1] + delta.y(), pos[2] + delta.z());
  }

  void ZoomAbout(double factor, const QPointF& logical) {
    auto_fit = false;
    vtkCamera* cam = renderer->GetActiveCamera();
    const auto before = Ground(ToDisplay(logical));
    if (cam->GetParallelProjection()) {
      cam->SetParallelScale(std::max(0.05, cam->GetParallelScale() / factor));
    } else {
      cam->Dolly(factor);
    }
    renderer->ResetCameraClippingRange();
    const auto after = Ground(ToDisplay(logical));
    if (before && after && cam->GetParallelProjection()) {
      const Eigen::Vector2d d = *before - *after;
      double fp[3], pos[3];
      cam->GetFocalPoint(fp);
      cam->GetPosition(pos);
      cam->SetFocalPoint(fp[0] + d.x(), fp[1] + d.y(), fp[2]);
      cam->SetPosition(pos[0] + d.x(), pos[1] + d.y(), pos[2]);
    }
  }

  void ForwardToInteractor(QMouseEvent* event, unsigned long vtk_event) {
    const Eigen::Vector2d d = ToDisplay(event->position());
    interactor->SetEventInformation(static_cast<int>(d.x()), static_cast<int>(d.y()),
                                    (event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                    (event->modifiers() & Qt::ShiftModifier) ? 1 : 0);
    interactor->InvokeEvent(vtk_event, nullptr);
  }
};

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

std::vector<MapLabel> MapView::VisibleLocationLabels() const {
  std::vector<MapLabel> out;
  const Impl& d = *impl_;
  const double dpr = d.Dpr();
  for (std::size_t i = 0; i < d.labels.size(); ++i) {
    if (!d.labels[i]->GetVisibility()) continue;
    const auto& r = d.label_places[i].rect;
    // Display pixels (y up) to logical widget pixels (y down).
    out.push_back({QString::fromUtf8(d.labels[i]->GetInput()),
                   QRectF(QPointF(r[0] / dpr, (d.HeightPx() - 1 - r[3]) / dpr),
                          QPointF(r[2] / dpr, (d.HeightPx() - 1 - r[1]) / dpr))});
  }
  return out;
}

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

MapPick MapView::PickAt(const QPoint& logical_pos) const {
  return impl_->Pick(impl_->ToDisplay(logical_pos));
}

std::optional<Eigen::Vector2d> MapView::GroundAt(const QPoint& logical_pos) const {
  return impl_->Ground(impl_->ToDisplay(logical_pos));
}

std::optional<QPointF> MapView::ProjectToWidget(const Eigen::Vector3d& point_in_world) const {
  const auto d = impl_->WorldToDisplay(point_in_world);
  if (!d) return std::nullopt;
  const double dpr = impl_->Dpr();
  return QPointF(d->x() / dpr, (impl_->HeightPx() - 1 - d->y()) / dpr);
}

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

void MapView::mousePressEvent(QMouseEvent* event) {
  Impl& d = *impl_;
  d.press_pos = d.last_pos = event->position().toPoint();
  d.moved = false;
  setFocus();
  if (event->button() == Qt::LeftButton) {
    // The measure tool never edits: a press there pans.
    const MapPick pick = d.measure_mode ? MapPick() : PickAt(d.press_pos);
    if (pick.kind == MapPick::Kind::kRouteVertex) {
      d.drag = Impl::Drag::kVertex;
      d.drag_route = pick.route_id;
      d.drag_vertex = pick.index;
      emit VertexSelected(pick.route_id, pick.index);
      return;
    }
    if (!d.draw_mode && pick.kind == MapPick::Kind::kLocation) {
      d.drag = Impl::Drag::kLocation;
      d.drag_route = pick.route_id;
      d.drag_location = pick.index;
      return;
    }
    if (!d.top_view) {
      d.drag = Impl::Drag::kOrbit;
      d.ForwardToInteractor(event, vtkCommand::LeftButtonPressEvent);
      return;
    }
    d.drag = Impl::Drag::kPan;
  } else if (event->button() == Qt::MiddleButton) {
    d.drag = Impl::Drag::kPan;
  } else if (event->button() == Qt::RightButton && !d.top_view) {
    d.drag = Impl::Drag::kOrbit;
    d.ForwardToInteractor(event, vtkCommand::LeftButtonPressEvent);
  }
}

void MapView::mouseMoveEvent(QMouseEvent* event) {
  Impl& d = *impl_;
  const QPoint pos = event->position().toPoint();
  if ((pos - d.press_pos).manhattanLength() > 3) d.moved = true;
  switch (d.drag) {
    case Impl::Drag::kVertex:
      if (d.moved) {
        if (const auto g = GroundAt(pos)) emit VertexDragged(d.drag_route, d.drag_vertex, *g);
      }
      break;
    case Impl::Drag::kLocation:
      if (d.moved) {
        if (const auto g = GroundAt(pos)) emit LocationDragged(d.drag_route, d.drag_location, *g);
      }
      break;
    case Impl::Drag::kPan:
      d.Pan(d.last_pos, pos);
      update();
      break;
    case Impl::Drag::kOrbit:
      d.auto_fit = false;
      d.ForwardToInteractor(event, vtkCommand::MouseMoveEvent);
      update();
      break;
    case Impl::Drag::kNone:
      if (const auto g = GroundAt(pos); g && d.measure_mode && d.measure_from && !d.measure_done) {
        d.measure_to = *g;
        d.RebuildMeasure();
        update();
        emit MeasureChanged(*d.measure_from, *g);
      }
      if (const auto g = GroundAt(pos)) {
        emit HoverChanged(tr("x %1 m, y %2 m").arg(g->x(), 0, 'f', 2).arg(g->y(), 0, 'f', 2));
      }
      break;
  }
  d.last_pos = pos;
}

void MapView::mouseReleaseEvent(QMouseEvent* event) {
  Impl& d = *impl_;
  const QPoint pos = event->position().toPoint();
  const Impl::Drag drag = d.drag;
  d.drag = Impl::Drag::kNone;
  if (drag == Impl::Drag::kOrbit) {
    d.ForwardToInteractor(event, vtkCommand::LeftButtonReleaseEvent);
    update();
  }
  if (drag == Impl::Drag::kVertex) {
    if (d.moved) {
      emit VertexDragFinished(d.drag_route, d.drag_vertex);
    } else {
      emit Picked(PickAt(pos));
    }
    return;
  }
  if (drag == Impl::Drag::kLocation && d.moved) {
    emit LocationDragFinished(d.drag_route, d.drag_location);
    return;
  }
  if (event->button() == Qt::LeftButton && !d.moved) {
    if (d.measure_mode) {
      if (const auto g = GroundAt(pos)) {
        if (!d.measure_from || d.measure_done) {
          d.measure_from = *g;
          d.measure_to.reset();
          d.measure_done = false;
        } else {
          d.measure_to = *g;
          d.measure_done = true;
          emit Measured(*d.measure_from, *g);
        }
        d.RebuildMeasure();
        update();
      }
      return;
    }
    if (d.draw_mode) {
      if (const auto g = GroundAt(pos)) emit GroundClicked(*g);
    } else {
      const MapPick pick = PickAt(pos);
      if (pick.kind == MapPick::Kind::kLocation) SetSelectedLocation(pick.route_id, pick.index);
      emit Picked(pick);
    }
  }
}

void MapView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (impl_->draw_mode && event->button() == Qt::LeftButton) {
    emit FinishRequested();
    return;
  }
  QOpenGLWidget::mouseDoubleClickEvent(event);
}

void MapView::resizeEvent(QResizeEvent* event) {
  QOpenGLWidget::resizeEvent(event);
  impl_->PlaceLegend();
}

void MapView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps == 0) return;
  impl_->ZoomAbout(std::pow(1.15, steps), event->position());
  update();
  event->accept();
}

void MapView::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
      emit DeleteRequested();
      return;
    case Qt::Key_Return:
    case Qt::Key_Enter:
      emit FinishRequested();
      return;
    case Qt::Key_Escape:
      if (impl_->measure_mode) {
        impl_->measure_from.reset();
        impl_->measure_to.reset();
        impl_->measure_done = false;
        impl_->RebuildMeasure();
        update();
        emit MeasureCancelled();
        return;
      }
      emit CancelRequested();
      return;
    case Qt::Key_Plus:
    case Qt::Key_Equal:
      Zoom(1.25);
      return;
    case Qt::Key_Minus:
      Zoom(0.8);
      return;
    default:
      QOpenGLWidget::keyPressEvent(event);
  }
}

}  // namespace viewseq::widgets
