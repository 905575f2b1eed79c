#pragma once

#include <QImage>
#include <QOpenGLWidget>
#include <QRectF>
#include <QString>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "widgets/map_scene.h"

namespace viewseq::widgets {

// Layers of the map view, each toggleable (LayerPanel).
enum class MapLayer {
  kPoints,
  kEstimatedTrajectory,
  kTruthTrajectory,
  kCameras,
  kWorld,
  kRoutes,
  kLocations,
  kGrid,
  kScaleBar,
  kAxes,
};
constexpr int kMapLayerCount = 10;

enum class PointColoring { kHeight, kObservations, kPlain };

// Highlighted geometry drawn over every layer, e.g. an inspected window's pyramidal frustum,
// the map points inside it and its virtual plane patch (the paper's Fig. 6).
struct MapOverlay {
  std::vector<std::array<Eigen::Vector3d, 2>> segments;  // drawn as orange lines
  std::vector<Eigen::Vector3d> points;                   // drawn as large red points
  std::vector<std::array<Eigen::Vector3d, 4>> patches;   // drawn as translucent cyan quads
  bool empty() const { return segments.empty() && points.empty() && patches.empty(); }
};

// The coverage prediction (engine ViewCoverageGrid as plain data), drawn on the ground under
// every other layer, and the places flagged on routes (red rings).
struct MapCoverage {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // centre of cell (0, 0)
  double cell_m = 1;
  int cols = 0, rows = 0;
  double ground_z = 0;
  std::vector<float> score;  // row-major, row 0 at the smallest y; NaN cells are not drawn
  double full_score = 0.5;   // drawn as fully covered (the top of the colour ramp)
  std::vector<Eigen::Vector2d> flags;
  bool empty() const { return score.empty(); }
};

// A location label as drawn: its text and where (logical widget pixels, as the declutter
// reserved it).
struct MapLabel {
  QString text;
  QRectF rect;
};

// What a click hit.
struct MapPick {
  enum class Kind { kNothing, kPoint, kCamera, kLocation, kRouteVertex, kRouteSegment, kGround };
  Kind kind = Kind::kNothing;
  // Point / camera index, location index within its route, vertex index, segment index (the
  // segment from vertex index to index + 1).
  int index = -1;
  int route_id = -1;  // for kLocation, kRouteVertex and kRouteSegment
  int id = -1;        // camera id or location id
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  QString Describe() const;  // one line for the status bar (routes named by id)
  // The same with route and location names (`route_name`, `location_name`).
  QString Describe(const QString& route_name, const QString& location_name) const;
};

// The 3D map: a QOpenGLWidget hosting a VTK render window (no VTK in this header). Top view
// (orthographic, north up) by default; left drag rotates in 3D orbit mode and pans in top
// view, middle drag pans, wheel zooms about the cursor. Picking works in device pixels so it
// is correct on high-DPI screens.
//
// Editing: in both the select tool (the default) and draw mode, pressing on a vertex handle
// of an editable route and dragging emits VertexDragged (once per move) and
// VertexDragFinished. In the select tool pressing on a location and dragging emits
// LocationDragged and LocationDragFinished (the live preview follows it); a click emits
// Picked; dragging elsewhere pans. In draw mode a left click on the ground emits
// GroundClicked and a double click FinishRequested. Delete, Return/Enter and Escape emit the
// matching key signals. The view never edits routes itself (RouteEditor does); it only draws
// the selection it is given (SetSelection).
//
// All methods must be called from the GUI thread.
class MapView : public QOpenGLWidget {
  Q_OBJECT

 public:
  explicit MapView(QWidget* parent = nullptr);
  ~MapView() override;

  // Replaces everything drawn. Keeps the camera unless `fit` is set.
  void SetScene(const MapScene& scene, bool fit = false);
  const MapScene& scene() const;
  // Replaces only the routes (cheap; used while editing).
  void SetRoutes(const std::vector<SceneRoute>& routes);

  void SetLayerVisible(MapLayer layer, bool visible);
  bool IsLayerVisible(MapLayer layer) const;
  void SetPointColoring(PointColoring coloring);
  PointColoring point_coloring() const;
  void SetPointSize(double pixels);
  double point_size() const;
  // Replaces the overlay; an empty one clears it.
  void SetOverlay(const MapOverlay& overlay);
  // Replaces the coverage overlay (an empty one clears it); drawn while coverage is visible,
  // with a legend in the view's top right corner.
  void SetCoverage(const MapCoverage& coverage);
  const MapCoverage& coverage() const;
  void SetCoverageVisible(bool visible);
  bool IsCoverageVisible() const;
  // The legend widget (for tests); shown with the coverage.
  QWidget* coverage_legend() const;
  // The overlay's colour of a coverage fraction in [0, 1] (muted red, amber, green; drawn
  // opaque on the ground).
  static Rgb CoverageColor(double fraction);
  // Marks one frame of the acquisition run (the time scrubber's, ImageBrowser): a large cyan
  // arrow in a ring at `position`, facing the ground-plane part of `forward`, drawn over every
  // layer; nullopt clears it.
  void SetFrameMarker(const std::optional<Eigen::Vector3d>& position,
                      const Eigen::Vector3d& forward = Eigen::Vector3d::UnitX());
  std::optional<Eigen::Vector3d> frame_marker() const;
  // Highlights one location (route id and location index); (-1, -1) clears.
  void SetSelectedLocation(int route_id, int location_index);
  // Highlights a route (drawn wider and brighter, its handles larger) and one of its vertices
  // (-1: none); route_id -1 clears.
  void SetSelection(int route_id, int vertex_index);
  int selected_route() const;
  int selected_vertex() const;
  void SetBackground(const Rgb& color);
  // Grid spacing in metres (also the snapping step of RouteEditor).
  void SetGridSpacing(double metres);
  double grid_spacing() const;

  // Camera: orthographic top view (default) or perspective 3D orbit.
  void SetTopView(bool top);
  bool IsTopView() const;
  void FitAll();
  // Zooms by a factor about the view centre (> 1 zooms in).
  void Zoom(double factor);

  void SetDrawMode(bool on);
  bool IsDrawMode() const;
  // The measure tool: a click sets the start, the line follows the cursor (MeasureChanged),
  // a second click ends it (Measured) and the next click starts a new one; Escape clears it
  // (MeasureCancelled). Nothing is edited. Dragging still pans.
  void SetMeasureMode(bool on);
  bool IsMeasureMode() const;

  // Picking at a position in logical widget pixels (as in mouse events).
  MapPick PickAt(const QPoint& logical_pos) const;
  // The point on the ground plane z = 0 under a logical widget position.
  std::optional<Eigen::Vector2d> GroundAt(const QPoint& logical_pos) const;
  // Logical widget position of a world point (for tests and overlays).
  std::optional<QPointF> ProjectToWidget(const Eigen::Vector3d& point_in_world) const;

  // The location labels shown at the last render (decluttered: none overlaps another).
  std::vector<MapLabel> VisibleLocationLabels() const;

  // Renders the current view off screen at the widget's size and returns it, with the
  // visible child widgets (the coverage legend) drawn over it.
  QImage Snapshot();

 signals:
  void Picked(const viewseq::widgets::MapPick& pick);
  void GroundClicked(const Eigen::Vector2d& point_on_ground);
  void VertexDragged(int route_id, int vertex_index, const Eigen::Vector2d& point_on_ground);
  void VertexDragFinished(int route_id, int vertex_index);
  void VertexSelected(int route_id, int vertex_index);
  void LocationDragged(int route_id, int location_index, const Eigen::Vector2d& point_on_ground);
  void LocationDragFinished(int route_id, int location_index);
  void DeleteRequested();
  void FinishRequested();
  void CancelRequested();
  void HoverChanged(const QString& text);
  void MeasureChanged(const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  void Measured(const Eigen::Vector2d& from, const Eigen::Vector2d& to);
  void MeasureCancelled();

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace viewseq::widgets
