// Projection and picking in the map view: world to device pixels, the ground under a
// pixel, and what a click hits.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

std::optional<Eigen::Vector2d> MapView::Impl::WorldToDisplay(const Eigen::Vector3d& p) const {
  renderer->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
  renderer->WorldToDisplay();
  double d[3];
  renderer->GetDisplayPoint(d);
  if (!std::isfinite(d[0]) || !std::isfinite(d[1]) || d[2] < 0 || d[2] > 1) return std::nullopt;
  return Eigen::Vector2d(d[0], d[1]);
}

std::optional<Eigen::Vector2d> MapView::Impl::Ground(const Eigen::Vector2d& display) const {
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

MapPick MapView::Impl::Pick(const Eigen::Vector2d& display) const {
  MapPick best;
  double best_d = 10 * Dpr();
  auto consider = [&](const Eigen::Vector3d& p, MapPick::Kind kind, int index, int route_id, int id,
                      double bonus) {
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

}  // namespace viewseq::widgets
