// The map view's mouse and keys: panning, zooming, orbiting, dragging vertices and
// locations, drawing, measuring.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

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
