#include "widgets/layer_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QVBoxLayout>

namespace viewseq::widgets {

QString LayerPanel::LayerName(MapLayer layer) {
  switch (layer) {
    case MapLayer::kPoints:
      return tr("Map points");
    case MapLayer::kEstimatedTrajectory:
      return tr("Estimated trajectory");
    case MapLayer::kTruthTrajectory:
      return tr("Ground-truth trajectory");
    case MapLayer::kCameras:
      return tr("Keyframes");
    case MapLayer::kWorld:
      return tr("World geometry");
    case MapLayer::kRoutes:
      return tr("Routes");
    case MapLayer::kLocations:
      return tr("Locations");
    case MapLayer::kGrid:
      return tr("Grid");
    case MapLayer::kScaleBar:
      return tr("Scale bar");
    case MapLayer::kAxes:
      return tr("Axes");
  }
  return {};
}

LayerPanel::LayerPanel(MapView* view, QWidget* parent) : QWidget(parent), view_(view) {
  auto* layout = new QVBoxLayout(this);
  auto* group = new QGroupBox(tr("Layers"), this);
  auto* group_layout = new QVBoxLayout(group);
  for (int i = 0; i < kMapLayerCount; ++i) {
    const auto layer = static_cast<MapLayer>(i);
    auto* box = new QCheckBox(LayerName(layer), group);
    box->setAccessibleName(LayerName(layer));
    box->setToolTip(tr("Show or hide: %1").arg(LayerName(layer)));
    box->setChecked(view_->IsLayerVisible(layer));
    connect(box, &QCheckBox::toggled, this,
            [this, layer](bool on) { view_->SetLayerVisible(layer, on); });
    group_layout->addWidget(box);
    boxes_[i] = box;
  }
  layout->addWidget(group);

  auto* form = new QFormLayout();
  coloring_ = new QComboBox(this);
  coloring_->addItem(tr("Height"), static_cast<int>(PointColoring::kHeight));
  coloring_->addItem(tr("Observation count"), static_cast<int>(PointColoring::kObservations));
  coloring_->addItem(tr("Plain (image colour)"), static_cast<int>(PointColoring::kPlain));
  coloring_->setAccessibleName(tr("Point colouring"));
  coloring_->setToolTip(tr("How map points are coloured"));
  connect(coloring_, &QComboBox::currentIndexChanged, this, [this](int index) {
    view_->SetPointColoring(static_cast<PointColoring>(coloring_->itemData(index).toInt()));
  });
  form->addRow(tr("Colour by"), coloring_);

  point_size_ = new QDoubleSpinBox(this);
  point_size_->setRange(1, 20);
  point_size_->setSingleStep(0.5);
  point_size_->setSuffix(tr(" px"));
  point_size_->setAccessibleName(tr("Point size"));
  point_size_->setToolTip(tr("Size of map points on screen"));
  connect(point_size_, &QDoubleSpinBox::valueChanged, this,
          [this](double v) { view_->SetPointSize(v); });
  form->addRow(tr("Point size"), point_size_);

  grid_ = new QDoubleSpinBox(this);
  grid_->setRange(0.1, 100);
  grid_->setSingleStep(1);
  grid_->setSuffix(tr(" m"));
  grid_->setAccessibleName(tr("Grid spacing"));
  grid_->setToolTip(tr("Grid spacing, also the step of vertex snapping"));
  connect(grid_, &QDoubleSpinBox::valueChanged, this,
          [this](double v) { view_->SetGridSpacing(v); });
  form->addRow(tr("Grid"), grid_);
  layout->addLayout(form);
  layout->addStretch(1);
  SyncFromView();
}

void LayerPanel::SyncFromView() {
  for (int i = 0; i < kMapLayerCount; ++i) {
    const QSignalBlocker block(boxes_[i]);
    boxes_[i]->setChecked(view_->IsLayerVisible(static_cast<MapLayer>(i)));
  }
  {
    const QSignalBlocker block(coloring_);
    coloring_->setCurrentIndex(coloring_->findData(static_cast<int>(view_->point_coloring())));
  }
  {
    const QSignalBlocker block(point_size_);
    point_size_->setValue(view_->point_size());
  }
  const QSignalBlocker block(grid_);
  grid_->setValue(view_->grid_spacing());
}

}  // namespace viewseq::widgets
