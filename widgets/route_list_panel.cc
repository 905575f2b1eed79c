#include "widgets/route_list_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "widgets/map_scene.h"
#include "widgets/route_editor.h"
#include "widgets/route_heading.h"
#include "widgets/widget_resources.h"

namespace viewseq::widgets {

RouteListPanel::RouteListPanel(RouteDocument* document, RouteEditor* editor, QWidget* parent)
    : QWidget(parent), document_(document), editor_(editor) {
  EnsureWidgetResources();
  auto* layout = new QVBoxLayout(this);
  AddListAndButtons(layout);
  AddFields(layout);
  ConnectFields();
  ConnectSelection();
  Rebuild();
}

void RouteListPanel::AddListAndButtons(QVBoxLayout* layout) {
  tree_ = new QTreeWidget(this);
  tree_->setColumnCount(3);
  tree_->setHeaderLabels({tr("Route"), tr("Length"), tr("Locations")});
  tree_->setRootIsDecorated(false);
  tree_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  tree_->setAccessibleName(tr("Routes"));
  tree_->setToolTip(tr("Routes of the project: tick to show, double-click a name to rename"));
  layout->addWidget(tree_, 1);

  auto* buttons = new QHBoxLayout();
  auto* add = new QPushButton(QIcon(":/viewseq/icons/draw_route.svg"), tr("Draw"), this);
  add->setToolTip(tr("Draw a new route on the map (Ctrl+R)"));
  add->setAccessibleName(tr("Draw a new route"));
  auto* duplicate = duplicate_ = new QPushButton(tr("Duplicate"), this);
  duplicate->setToolTip(tr("Duplicate the selected route"));
  duplicate->setAccessibleName(tr("Duplicate route"));
  auto* remove = remove_ = new QPushButton(tr("Delete"), this);
  remove->setToolTip(tr("Delete the selected route"));
  remove->setAccessibleName(tr("Delete route"));
  buttons->addWidget(add);
  buttons->addWidget(duplicate);
  buttons->addWidget(remove);
  layout->addLayout(buttons);

  connect(add, &QPushButton::clicked, this, [this] { editor_->Start(); });
  connect(duplicate, &QPushButton::clicked, this, [this] {
    if (SelectedRoute() >= 0) SelectRoute(document_->DuplicateRoute(SelectedRoute()));
  });
  connect(remove, &QPushButton::clicked, this, [this] {
    if (SelectedRoute() < 0) return;
    editor_->Select(SelectedRoute(), -1);
    editor_->DeleteSelection();
  });
}

void RouteListPanel::AddFields(QVBoxLayout* layout) {
  auto* options = new QHBoxLayout();
  options->addWidget(new QLabel(tr("Spacing"), this));
  spacing_ = new QDoubleSpinBox(this);
  spacing_->setRange(0.5, 100);
  spacing_->setDecimals(1);
  spacing_->setValue(10);
  spacing_->setSuffix(tr(" m"));
  spacing_->setAccessibleName(tr("Location spacing"));
  spacing_->setToolTip(tr("Distance between locations along the selected route"));
  options->addWidget(spacing_);
  options->addStretch(1);
  layout->addLayout(options);

  // The selected vertex, for numeric entry (one undo step per change).
  auto* vertex = new QHBoxLayout();
  vertex_label_ = new QLabel(tr("Vertex"), this);
  vertex->addWidget(vertex_label_);
  for (QDoubleSpinBox** box : {&vertex_x_, &vertex_y_}) {
    *box = new QDoubleSpinBox(this);
    (*box)->setRange(-100000, 100000);
    (*box)->setDecimals(2);
    (*box)->setSingleStep(0.5);
    (*box)->setSuffix(tr(" m"));
    (*box)->setKeyboardTracking(false);
    (*box)->setEnabled(false);
  }
  vertex_x_->setPrefix(tr("x "));
  vertex_y_->setPrefix(tr("y "));
  vertex_x_->setAccessibleName(tr("Vertex x"));
  vertex_y_->setAccessibleName(tr("Vertex y"));
  vertex_x_->setToolTip(tr("x of the selected vertex (click a vertex on the map to select it)"));
  vertex_y_->setToolTip(tr("y of the selected vertex (click a vertex on the map to select it)"));
  vertex->addWidget(vertex_x_);
  vertex->addWidget(vertex_y_);
  layout->addLayout(vertex);

  // The heading at the selected vertex: typing one turns the route after it about the vertex.
  auto* heading = new QHBoxLayout();
  heading->addWidget(new QLabel(tr("Heading"), this));
  heading_ = new QDoubleSpinBox(this);
  heading_->setRange(-180, 180);
  heading_->setWrapping(true);
  heading_->setDecimals(1);
  heading_->setSingleStep(5);
  heading_->setSuffix(tr(" deg"));
  heading_->setKeyboardTracking(false);
  heading_->setEnabled(false);
  heading_->setAccessibleName(tr("Vertex heading"));
  heading_->setToolTip(
      tr("Direction of the route leaving the selected vertex, counter-clockwise from east; "
         "typing one turns the rest of the route about the vertex"));
  heading->addWidget(heading_);
  heading->addStretch(1);
  layout->addLayout(heading);

  options = new QHBoxLayout();
  snap_ = new QCheckBox(tr("Snap to grid"), this);
  snap_->setAccessibleName(tr("Snap to grid"));
  snap_->setToolTip(tr("Round new and moved vertices to the grid"));
  options->addWidget(snap_);
  layout->addLayout(options);
}

void RouteListPanel::ConnectFields() {
  connect(spacing_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    editor_->SetDefaultSpacing(v);
    if (rebuilding_) return;
    const int id = SelectedRoute();
    const StudioRoute* r = document_->Find(id);
    if (r != nullptr && r->spacing_m != v) document_->SetSpacing(id, v);
  });
  connect(snap_, &QCheckBox::toggled, this, [this](bool on) { editor_->SetSnapToGrid(on); });
  auto move_vertex = [this] {
    if (rebuilding_) return;
    const StudioRoute* r = document_->Find(editor_->selected_route());
    const int v = editor_->selected_vertex();
    if (r == nullptr || v < 0 || v >= static_cast<int>(r->vertices.size())) return;
    const Eigen::Vector2d p(vertex_x_->value(), vertex_y_->value());
    if ((r->vertices[v] - p).norm() < 1e-9) return;
    const int id = r->id;
    document_->MoveVertex(id, v, p);
    document_->EndVertexMove();
  };
  connect(heading_, &QDoubleSpinBox::valueChanged, this, [this](double degrees) {
    if (rebuilding_) return;
    const StudioRoute* r = document_->Find(editor_->selected_route());
    const int v = editor_->selected_vertex();
    if (r == nullptr || !r->editable) return;
    const std::optional<double> now = VertexHeading(r->vertices, v);
    if (!now || std::abs(std::remainder(degrees * M_PI / 180 - *now, 2 * M_PI)) < 1e-9) return;
    const int id = r->id;
    document_->SetVertices(id, WithVertexHeading(r->vertices, v, degrees * M_PI / 180),
                           tr("Set heading of vertex %1").arg(v + 1));
  });
  connect(vertex_x_, &QDoubleSpinBox::valueChanged, this, move_vertex);
  connect(vertex_y_, &QDoubleSpinBox::valueChanged, this, move_vertex);
}

void RouteListPanel::ConnectSelection() {
  connect(editor_, &RouteEditor::SelectionChanged, this, [this](int route_id, int) {
    if (route_id >= 0 && route_id != SelectedRoute()) SelectRoute(route_id);
    ShowSelection();
  });
  connect(tree_, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem* item, int column) {
    if (rebuilding_ || column != 0) return;
    const int id = item->data(0, Qt::UserRole).toInt();
    const StudioRoute* r = document_->Find(id);
    if (r == nullptr) return;
    const bool visible = item->checkState(0) == Qt::Checked;
    if (visible != r->visible) document_->SetRouteVisible(id, visible);
    r = document_->Find(id);
    if (r != nullptr && item->text(0) != r->name && !item->text(0).trimmed().isEmpty()) {
      document_->RenameRoute(id, item->text(0).trimmed());
    }
  });
  connect(tree_, &QTreeWidget::currentItemChanged, this, [this] {
    if (rebuilding_) return;
    const int id = SelectedRoute();
    if (id != editor_->selected_route()) editor_->Select(id, -1);
    ShowSelection();
    emit SelectionChanged(id);
  });
  connect(document_, &RouteDocument::RoutesChanged, this, &RouteListPanel::Rebuild);
}

int RouteListPanel::SelectedRoute() const {
  const QTreeWidgetItem* item = tree_->currentItem();
  return item == nullptr ? -1 : item->data(0, Qt::UserRole).toInt();
}

void RouteListPanel::SelectRoute(int id) {
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    if (tree_->topLevelItem(i)->data(0, Qt::UserRole).toInt() == id) {
      tree_->setCurrentItem(tree_->topLevelItem(i));
    }
  }
}

void RouteListPanel::Rebuild() {
  rebuilding_ = true;
  const int selected = SelectedRoute();
  tree_->clear();
  for (const StudioRoute& r : document_->routes()) {
    auto* item = new QTreeWidgetItem(tree_);
    item->setData(0, Qt::UserRole, r.id);
    item->setText(0, r.name);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable |
                   (r.editable ? Qt::ItemIsEditable : Qt::NoItemFlags));
    const Rgb c = r.editable ? RouteColor(r.id - 1) : Rgb{0.75, 0.45, 0.95};
    QPixmap swatch(12, 12);
    swatch.fill(QColor::fromRgbF(static_cast<float>(c.r), static_cast<float>(c.g),
                                 static_cast<float>(c.b)));
    item->setIcon(0, QIcon(swatch));
    item->setCheckState(0, r.visible ? Qt::Checked : Qt::Unchecked);
    item->setText(1, tr("%1 m").arg(r.LengthM(), 0, 'f', 1));
    item->setText(2, QString::number(PlaceRouteLocations(r.vertices, r.spacing_m).size()));
    item->setToolTip(0, r.editable ? tr("Editable route") : tr("Route of the world (reference)"));
    if (r.id == selected) tree_->setCurrentItem(item);
  }
  rebuilding_ = false;
  ShowSelection();
}

void RouteListPanel::ShowSelection() {
  const bool was = rebuilding_;
  rebuilding_ = true;
  const StudioRoute* r = document_->Find(SelectedRoute());
  const bool editable = r != nullptr && r->editable;
  if (r != nullptr) {
    const QSignalBlocker block(spacing_);
    spacing_->setValue(r->spacing_m);
  }
  spacing_->setEnabled(r == nullptr || editable);
  remove_->setEnabled(editable);
  duplicate_->setEnabled(r != nullptr);
  const int v =
      r != nullptr && r->id == editor_->selected_route() ? editor_->selected_vertex() : -1;
  const bool has_vertex = v >= 0 && v < static_cast<int>(r->vertices.size());
  vertex_x_->setEnabled(has_vertex && editable);
  vertex_y_->setEnabled(has_vertex && editable);
  vertex_label_->setText(has_vertex ? tr("Vertex %1").arg(v + 1) : tr("Vertex"));
  if (has_vertex) {
    vertex_x_->setValue(r->vertices[v].x());
    vertex_y_->setValue(r->vertices[v].y());
  }
  const std::optional<double> heading = has_vertex ? VertexHeading(r->vertices, v) : std::nullopt;
  heading_->setEnabled(heading.has_value() && editable);
  if (heading) heading_->setValue(*heading * 180 / M_PI);
  rebuilding_ = was;
}

}  // namespace viewseq::widgets
