#pragma once

#include <QWidget>

#include "widgets/map_view.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;

namespace viewseq::widgets {

// Toggles of the map view's layers, point colouring and size, grid spacing. Binds directly
// to a MapView. GUI thread only.
class LayerPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LayerPanel(MapView* view, QWidget* parent = nullptr);
  // Re-reads the view's state (after a project load changed it).
  void SyncFromView();
  static QString LayerName(MapLayer layer);

 private:
  MapView* view_;
  QCheckBox* boxes_[kMapLayerCount] = {};
  QComboBox* coloring_ = nullptr;
  QDoubleSpinBox* point_size_ = nullptr;
  QDoubleSpinBox* grid_ = nullptr;
};

}  // namespace viewseq::widgets
