#pragma once

#include <QObject>

#include "widgets/map_view.h"
#include "widgets/route_document.h"

namespace viewseq::widgets {

// The draw tool: turns MapView's drawing signals into RouteDocument edits. Start() begins a
// new route (or continues `route_id`); clicks add vertices, drags move them, Delete removes
// the selected vertex, Enter or a double click finishes, Escape cancels (a new route being
// drawn is removed, vertices added since Start() are undone). Snapping rounds vertices to
// the map view's grid spacing. GUI thread only.
class RouteEditor : public QObject {
  Q_OBJECT

 public:
  RouteEditor(MapView* view, RouteDocument* document, QObject* parent = nullptr);

  // Starts drawing; returns the route id being drawn (a new route when route_id < 0).
  int Start(int route_id = -1);
  void Finish();
  void Cancel();
  bool IsActive() const { return active_route_ >= 0; }
  int active_route() const { return active_route_; }

  void SetSnapToGrid(bool on) { snap_ = on; }
  bool snap_to_grid() const { return snap_; }
  void SetDefaultSpacing(double spacing_m) { default_spacing_m_ = spacing_m; }
  double default_spacing() const { return default_spacing_m_; }

 signals:
  void ActiveChanged(bool active);
  void StatusMessage(const QString& text);

 private:
  Eigen::Vector2d Snap(const Eigen::Vector2d& p) const;
  void OnGroundClicked(const Eigen::Vector2d& p);
  void OnVertexDragged(int route_id, int index, const Eigen::Vector2d& p);
  void OnVertexDragFinished(int route_id, int index);
  void OnDelete();

  MapView* view_;
  RouteDocument* document_;
  int active_route_ = -1;
  bool created_route_ = false;
  int undo_index_at_start_ = 0;
  int selected_route_ = -1;
  int selected_vertex_ = -1;
  bool snap_ = false;
  double default_spacing_m_ = 10.0;
};

}  // namespace viewseq::widgets
