#pragma once

#include <QObject>

#include "widgets/map_view.h"
#include "widgets/route_document.h"

namespace viewseq::widgets {

// The route tools over MapView's signals, as RouteDocument edits (all undoable).
//
// Select (the default): a click on a route, one of its vertices or one of its locations
// selects the route (and the vertex), highlighted on the map with its handles; dragging a
// vertex of an editable route moves it; Delete removes the selected vertex, or the selected
// route when no vertex is selected. Routes that are not editable (the world's reference
// routes, an opened route package) can be selected but never changed.
//
// Draw (Start()), only for new routes or to extend `route_id`: clicks add vertices; dragging
// a vertex of the route being drawn moves it (other routes stay as they are, so Escape, which
// undoes what the tool did since Start(), never takes back an edit made elsewhere); Delete
// removes the last selected vertex; Enter or a double click finishes (a new route with fewer
// than two vertices is dropped). Snapping rounds vertices to the map view's grid spacing.
// GUI thread only.
class RouteEditor : public QObject {
  Q_OBJECT

 public:
  RouteEditor(MapView* view, RouteDocument* document, QObject* parent = nullptr);

  // Starts drawing; returns the route id being drawn (a new route when route_id < 0).
  int Start(int route_id = -1);
  void Finish();
  void Cancel();
  bool IsActive() const { return drawing_; }
  int active_route() const { return active_route_; }

  // The selection of the select tool (route id, vertex index; -1 = none). Select() also
  // highlights it on the map and emits SelectionChanged when it changed.
  void Select(int route_id, int vertex_index = -1);
  int selected_route() const { return selected_route_; }
  int selected_vertex() const { return selected_vertex_; }
  // Deletes the selection as Delete does; returns whether something was deleted.
  bool DeleteSelection();

  void SetSnapToGrid(bool on) { snap_ = on; }
  bool snap_to_grid() const { return snap_; }
  void SetDefaultSpacing(double spacing_m) { default_spacing_m_ = spacing_m; }
  double default_spacing() const { return default_spacing_m_; }

 signals:
  void ActiveChanged(bool active);
  void StatusMessage(const QString& text);
  void SelectionChanged(int route_id, int vertex_index);

 private:
  Eigen::Vector2d Snap(const Eigen::Vector2d& p) const;
  bool IsEditable(int route_id) const;
  void OnPicked(const MapPick& pick);
  void OnGroundClicked(const Eigen::Vector2d& p);
  void OnVertexDragged(int route_id, int index, const Eigen::Vector2d& p);
  void OnVertexDragFinished(int route_id, int index);
  void OnDelete();
  void OnRoutesChanged();

  MapView* view_;
  RouteDocument* document_;
  bool drawing_ = false;
  int active_route_ = -1;
  bool created_route_ = false;
  int undo_index_at_start_ = 0;
  int selected_route_ = -1;
  int selected_vertex_ = -1;
  bool snap_ = false;
  double default_spacing_m_ = 10.0;
};

}  // namespace viewseq::widgets
