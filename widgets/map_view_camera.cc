// The map view's camera: fitting, panning, zooming about the cursor, the scale bar, the
// axes' corner camera and the events forwarded to VTK's trackball interactor.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

void MapView::Impl::Fit() {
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

void MapView::Impl::UpdateScaleBar() {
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

void MapView::Impl::SyncAxesCamera() {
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

void MapView::Impl::Pan(const QPoint& from, const QPoint& to) {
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

void MapView::Impl::ZoomAbout(double factor, const QPointF& logical) {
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

void MapView::Impl::ForwardToInteractor(QMouseEvent* event, unsigned long vtk_event) {
  const Eigen::Vector2d d = ToDisplay(event->position());
  interactor->SetEventInformation(static_cast<int>(d.x()), static_cast<int>(d.y()),
                                  (event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                  (event->modifiers() & Qt::ShiftModifier) ? 1 : 0);
  interactor->InvokeEvent(vtk_event, nullptr);
}

}  // namespace viewseq::widgets
