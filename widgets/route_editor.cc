#include "widgets/route_editor.h"

#include <cmath>

namespace viewseq::widgets {

RouteEditor::RouteEditor(MapView* view, RouteDocument* document, QObject* parent)
    : QObject(parent), view_(view), document_(document) {
  connect(view_, &MapView::GroundClicked, this, &RouteEditor::OnGroundClicked);
  connect(view_, &MapView::VertexDragged, this, &RouteEditor::OnVertexDragged);
  connect(view_, &MapView::VertexDragFinished, this, &RouteEditor::OnVertexDragFinished);
  connect(view_, &MapView::VertexSelected, this, [this](int route_id, int index) {
    selected_route_ = route_id;
    selected_vertex_ = index;
  });
  connect(view_, &MapView::DeleteRequested, this, &RouteEditor::OnDelete);
  connect(view_, &MapView::FinishRequested, this, &RouteEditor::Finish);
  connect(view_, &MapView::CancelRequested, this, &RouteEditor::Cancel);
}

int RouteEditor::Start(int route_id) {
  if (IsActive()) Finish();
  undo_index_at_start_ = document_->undo_stack()->index();
  created_route_ = route_id < 0 || document_->Find(route_id) == nullptr;
  if (created_route_) {
    int n = static_cast<int>(document_->routes().size()) + 1;
    route_id = document_->AddRoute(tr("route %1").arg(n), {}, default_spacing_m_);
  }
  active_route_ = route_id;
  selected_route_ = route_id;
  selected_vertex_ = -1;
  view_->SetDrawMode(true);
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
  active_route_ = -1;
  view_->SetDrawMode(false);
  emit ActiveChanged(false);
  if (route != nullptr) {
    emit StatusMessage(tr("Route finished: %1 m").arg(route->LengthM(), 0, 'f', 1));
  }
}

void RouteEditor::Cancel() {
  if (!IsActive()) return;
  // Undo everything since Start (the new route included); the undone steps stay redoable.
  QUndoStack* stack = document_->undo_stack();
  while (stack->index() > undo_index_at_start_) stack->undo();
  active_route_ = -1;
  view_->SetDrawMode(false);
  emit ActiveChanged(false);
  emit StatusMessage(tr("Drawing cancelled"));
}

Eigen::Vector2d RouteEditor::Snap(const Eigen::Vector2d& p) const {
  if (!snap_) return p;
  const double step = view_->grid_spacing();
  return {std::round(p.x() / step) * step, std::round(p.y() / step) * step};
}

void RouteEditor::OnGroundClicked(const Eigen::Vector2d& p) {
  if (!IsActive()) return;
  document_->AddVertex(active_route_, Snap(p));
  if (const StudioRoute* r = document_->Find(active_route_)) {
    selected_route_ = active_route_;
    selected_vertex_ = static_cast<int>(r->vertices.size()) - 1;
  }
}

void RouteEditor::OnVertexDragged(int route_id, int index, const Eigen::Vector2d& p) {
  if (!view_->IsDrawMode()) return;
  const StudioRoute* r = document_->Find(route_id);
  if (r == nullptr || !r->editable) return;
  document_->MoveVertex(route_id, index, Snap(p));
}

void RouteEditor::OnVertexDragFinished(int, int) { document_->EndVertexMove(); }

void RouteEditor::OnDelete() {
  if (!view_->IsDrawMode()) return;
  const StudioRoute* r = document_->Find(selected_route_);
  if (r == nullptr || selected_vertex_ < 0 ||
      selected_vertex_ >= static_cast<int>(r->vertices.size())) {
    return;
  }
  document_->RemoveVertex(selected_route_, selected_vertex_);
  r = document_->Find(selected_route_);
  selected_vertex_ = (r != nullptr && !r->vertices.empty())
                         ? std::min(selected_vertex_, static_cast<int>(r->vertices.size()) - 1)
                         : -1;
}

}  // namespace viewseq::widgets
