// The map view's layers: the polydata of the points, trajectories, cameras, world,
// routes, coverage, measure line and frame marker, and the actors' styles.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

void MapView::Impl::Setup() {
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
  AddLayerActors();
  AddScaleBar();
}

void MapView::Impl::AddLayerActors() {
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
}

void MapView::Impl::AddScaleBar() {
  scale_mapper->SetColorModeToDirectScalars();
  scale_actor->SetMapper(scale_mapper);
  scale_actor->GetProperty()->SetLineWidth(2);
  scale_actor->GetProperty()->SetColor(1, 1, 1);
  renderer->AddActor2D(scale_actor);
  scale_text->GetTextProperty()->SetFontSize(13);
  scale_text->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
  renderer->AddActor2D(scale_text);
}

void MapView::Impl::RebuildPoints() {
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

void MapView::Impl::RebuildStatic() {
  RebuildPoints();
  RebuildTrajectories();
  RebuildCameras();
  RebuildWorld();
  RebuildGrid();
  RebuildRoutes();
}

void MapView::Impl::RebuildTrajectories() {
  {
    PolyBuilder b;
    std::vector<vtkIdType> ids;
    for (const Eigen::Vector3d& p : scene.estimated_trajectory) {
      ids.push_back(b.Add(p, Rgb{0.2, 0.55, 1.0}));
    }
    b.Polyline(ids);
    estimated.Set(b.Build());
  }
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

void MapView::Impl::RebuildCameras() {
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
    const std::array<std::array<double, 2>, 4> k = {{{-1, -0.7}, {1, -0.7}, {1, 0.7}, {-1, 0.7}}};
    for (int i = 0; i < 4; ++i) {
      corner[i] =
          b.Add(cam.position + s * (1.2 * f + 0.6 * k[i][0] * right + 0.6 * k[i][1] * up), c);
      b.Line(o, corner[i]);
    }
    b.Polyline({corner[0], corner[1], corner[2], corner[3], corner[0]});
  }
  cameras.Set(b.Build());
}

void MapView::Impl::RebuildWorld() {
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
  // Trees: an octagonal trunk line and a crown made of three crossed octagons.
  PolyBuilder b;
  const Rgb trunk{0.45, 0.3, 0.18}, crown{0.25, 0.62, 0.25};
  for (const SceneTree& t : scene.trees) {
    b.Line(b.Add(t.base, trunk), b.Add(t.base + Eigen::Vector3d(0, 0, t.trunk_height_m), trunk));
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

void MapView::Impl::RebuildGrid() {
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

void MapView::Impl::AddArrow(PolyBuilder& b, const Eigen::Vector3d& p, double heading, double size,
                             const Rgb& c) {
  const Eigen::Vector3d f(std::cos(heading), std::sin(heading), 0);
  const Eigen::Vector3d l(-f.y(), f.x(), 0);
  const Eigen::Vector3d base = p + Eigen::Vector3d(0, 0, 0.05);
  b.Polygon({b.Add(base + f * size, c), b.Add(base - f * 0.4 * size + l * 0.5 * size, c),
             b.Add(base - f * 0.15 * size, c), b.Add(base - f * 0.4 * size - l * 0.5 * size, c)});
}

void MapView::Impl::RebuildRoutes() {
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

void MapView::Impl::RebuildCoverage() {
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

void MapView::Impl::RebuildMeasure() {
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

void MapView::Impl::RebuildFrameMarker() {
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

void MapView::Impl::ApplyVisibility() {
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

Rgb MapView::CoverageColor(double t) {
  return RampColor(
      std::array<Rgb, 3>{Rgb{0.62, 0.17, 0.15}, Rgb{0.7, 0.56, 0.2}, Rgb{0.2, 0.55, 0.28}}, t);
}

}  // namespace viewseq::widgets
