#include "widgets/route_editor.h"

#include <algorithm>
#include <cmath>

namespace viewseq::widgets {

RouteEditor::RouteEditor(MapView* view, RouteDocument* document, QObject* parent)
    : QObject(parent), view_(view), document_(document) {
  connect(view_, &MapView::GroundClicked, this, &RouteEditor::OnGroundClicked);
  connect(view_, &MapView::VertexDragged, this, &RouteEditor::OnVertexDragged);
  connect(view_, &MapView::VertexDragFinished, this, &RouteEditor::OnVertexDragFinished);
  connect(view_, &MapView::VertexSelected, this, [this](int route_id, int index) {
    if (drawing_ && route_id != active_route_) return;
    Select(route_id, index);
  });
  connect(view_, &MapView::Picked, this, &RouteEditor::OnPicked);
  connect(view_, &MapView::DeleteRequested, this, &RouteEditor::OnDelete);
  connect(view_, &MapView::FinishRequested, this, &RouteEditor::Finish);
  connect(view_, &MapView::CancelRequested, this, &RouteEditor::Cancel);
  connect(document_, &RouteDocument::RoutesChanged, this, &RouteEditor::OnRoutesChanged);
}

int RouteEditor::Start(int route_id) {
  if (IsActive()) Finish();
  undo_index_at_start_ = document_->undo_stack()->index();
  created_route_ = route_id < 0 || document_->Find(route_id) == nullptr;
  if (created_route_) {
    // Names count up past the highest "route N" so that a deleted route's name is not reused.
    auto taken = [this](int k) {
      for (const StudioRoute& r : document_->routes()) {
        if (r.name == tr("route %1").arg(k)) return true;
      }
      return false;
    };
    int n = static_cast<int>(document_->routes().size()) + 1;
    while (taken(n)) ++n;
    route_id = document_->AddRoute(tr("route %1").arg(n), {}, default_spacing_m_);
  }
  drawing_ = true;
  active_route_ = route_id;
  view_->SetDrawMode(true);
  Select(route_id, -1);
  emit ActiveChanged(true);
  emit StatusMessage(
      tr("Click to add vertices, drag to move, Delete removes, Enter finishes, "
         "Esc cancels"));
  return route_id;
}

void RouteEditor::Finish() {
  if (!IsActive()) return;
  const StudioRoute* route = document_->Find(active_route_);
  if (created_route_ && route != nullptr && route->vertices.size() < 2) {
    // A route needs two vertices; a finished one-click route is discarded like Esc.
    Cancel();
    return;
  }
  drawing_ = false;
  const int finished = active_route_;
  active_route_ = -1;
  view_->SetDrawMode(false);
  Select(finished, -1);
  if (route != nullptr) {
    emit StatusMessage(tr("Route finished: %1 m. Next: Generate views (Jobs menu)")
                           .arg(route->LengthM(), 0, 'f', 1));
  }
  emit ActiveChanged(false);  // after the message: listeners may report problems of the route
}

void RouteEditor::Cancel() {
  if (!IsActive()) return;
  // Undo everything since Start (the new route included); the undone steps stay redoable.
  // Only the drawn route was edited meanwhile, so nothing else is taken back.
  QUndoStack* stack = document_->undo_stack();
  while (stack->index() > undo_index_at_start_) stack->undo();
  drawing_ = false;
  active_route_ = -1;
  view_->SetDrawMode(false);
  if (document_->Find(selected_route_) == nullptr) Select(-1, -1);
  emit ActiveChanged(false);
  emit StatusMessage(tr("Drawing cancelled"));
}

void RouteEditor::Select(int route_id, int vertex_index) {
  const StudioRoute* r = document_->Find(route_id);
  if (r == nullptr) route_id = -1;
  if (r == nullptr || vertex_index < 0 || vertex_index >= static_cast<int>(r->vertices.size())) {
    vertex_index = -1;
  }
  view_->SetSelection(route_id, vertex_index);
  if (route_id == selected_route_ && vertex_index == selected_vertex_) return;
  selected_route_ = route_id;
  selected_vertex_ = vertex_index;
  emit SelectionChanged(route_id, vertex_index);
}

bool RouteEditor::IsEditable(int route_id) const {
  const StudioRoute* r = document_->Find(route_id);
  return r != nullptr && r->editable;
}

Eigen::Vector2d RouteEditor::Snap(const Eigen::Vector2d& p) const {
  if (!snap_) return p;
  const double step = view_->grid_spacing();
  return {std::round(p.x() / step) * step, std::round(p.y() / step) * step};
}

void RouteEditor::OnPicked(const MapPick& pick) {
  if (drawing_) return;  // draw mode: clicks add vertices (GroundClicked)
  switch (pick.kind) {
    case MapPick::Kind::kRouteVertex:
      Select(pick.route_id, pick.index);
      break;
    case MapPick::Kind::kRouteSegment:
    case MapPick::Kind::kLocation:
      Select(pick.route_id, -1);
      break;
    default:
      Select(-1, -1);
  }
}

void RouteEditor::OnGroundClicked(const Eigen::Vector2d& p) {
  if (!IsActive()) return;
  document_->AddVertex(active_route_, Snap(p));
  if (const StudioRoute* r = document_->Find(active_route_)) {
    Select(active_route_, static_cast<int>(r->vertices.size()) - 1);
  }
}

void RouteEditor::OnVertexDragged(int route_id, int index, const Eigen::Vector2d& p) {
  if (drawing_ && route_id != active_route_) return;
  if (!IsEditable(route_id)) return;
  document_->MoveVertex(route_id, index, Snap(p));
  Select(route_id, index);
}

void RouteEditor::OnVertexDragFinished(int, int) { document_->EndVertexMove(); }

bool RouteEditor::DeleteSelection() {
  const StudioRoute* r = document_->Find(selected_route_);
  if (r == nullptr || !r->editable) {
    if (r != nullptr) emit StatusMessage(tr("Route %1 cannot be changed").arg(r->name));
    return false;
  }
  if (selected_vertex_ >= 0 && selected_vertex_ < static_cast<int>(r->vertices.size())) {
    document_->RemoveVertex(selected_route_, selected_vertex_);
    r = document_->Find(selected_route_);
    Select(selected_route_,
           (r != nullptr && !r->vertices.empty())
               ? std::min(selected_vertex_, static_cast<int>(r->vertices.size()) - 1)
               : -1);
    return true;
  }
  if (drawing_) return false;  // the route being drawn is dropped with Esc, not Delete
  const QString name = r->name;
  document_->RemoveRoute(selected_route_);
  Select(-1, -1);
  emit StatusMessage(tr("Deleted route %1 (Ctrl+Z brings it back)").arg(name));
  return true;
}

void RouteEditor::OnDelete() { DeleteSelection(); }

void RouteEditor::OnRoutesChanged() {
  // Undo and redo may remove the selected route or vertex.
  const StudioRoute* r = document_->Find(selected_route_);
  if (r == nullptr) {
    Select(-1, -1);
  } else if (selected_vertex_ >= static_cast<int>(r->vertices.size())) {
    Select(selected_route_, -1);
  } else {
    view_->SetSelection(selected_route_, selected_vertex_);
  }
}

}  // namespace viewseq::widgets
