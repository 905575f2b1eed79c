// Location labels of the map view, decluttered before every render.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

void MapView::Impl::DeclutterLabels() {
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

bool MapView::Impl::PlaceLabel(std::size_t i, bool force,
                               std::vector<std::array<double, 4>>* taken) {
  const auto d = WorldToDisplay(label_places[i].at);
  if (!d) return false;
  const double dpr = Dpr();
  const std::array<double, 4> r = {d->x(), d->y(), d->x() + 7.5 * dpr * label_places[i].characters,
                                   d->y() + 14 * dpr};
  for (const auto& t : *taken) {
    if (!force && r[0] < t[2] && t[0] < r[2] && r[1] < t[3] && t[1] < r[3]) return false;
  }
  taken->push_back(r);
  label_places[i].rect = r;
  return true;
}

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

}  // namespace viewseq::widgets
