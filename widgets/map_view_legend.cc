// The coverage overlay's legend in the map view's top right corner.
#include "widgets/map_view_impl.h"

namespace viewseq::widgets {

void MapView::Impl::PlaceLegend() {
  if (legend) legend->move(std::max(0, self->width() - legend->width() - 10), 10);
}

void CoverageLegend::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(20, 22, 26, 210));
  p.drawRoundedRect(rect(), 6, 6);
  p.setPen(QColor(240, 240, 240));
  QFont f = font();
  f.setBold(true);
  p.setFont(f);
  p.drawText(QRect(10, 4, width() - 20, 18), Qt::AlignLeft | Qt::AlignVCenter,
             MapView::tr("Predicted view coverage"));
  p.setFont(font());
  const QRect bar(10, 26, width() - 20, 12);
  QLinearGradient g(bar.topLeft(), bar.topRight());
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) g.setColorAt(t, ToQColor(MapView::CoverageColor(t)));
  p.fillRect(bar, g);
  p.drawText(QRect(10, 40, width() / 2, 14), Qt::AlignLeft | Qt::AlignVCenter, MapView::tr("poor"));
  p.drawText(QRect(width() / 2, 40, width() / 2 - 10, 14), Qt::AlignRight | Qt::AlignVCenter,
             MapView::tr("good"));
  p.setPen(QPen(QColor(235, 40, 40), 2.5));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(QPoint(17, 63), 5, 5);
  p.setPen(QColor(240, 240, 240));
  p.drawText(QRect(28, 56, width() - 38, 14), Qt::AlignLeft | Qt::AlignVCenter,
             MapView::tr("route leaves the covered area"));
}

}  // namespace viewseq::widgets
