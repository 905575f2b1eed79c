#pragma once

#include <QWidget>

#include "widgets/route_document.h"

class QTreeWidget;
class QTreeWidgetItem;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;
class QPushButton;
class QVBoxLayout;

namespace viewseq::widgets {

class RouteEditor;

// The route list: one row per route with its visibility, name (editable in place), length and
// location count; buttons to add (draw), duplicate, delete; the properties of the selection
// for numeric entry (the selected vertex's x, y and heading, the route's spacing) and the snapping
// toggle of the draw tool. The list and the map share the editor's selection. Routes that are
// not editable show their properties read-only. GUI thread only.
class RouteListPanel : public QWidget {
  Q_OBJECT

 public:
  RouteListPanel(RouteDocument* document, RouteEditor* editor, QWidget* parent = nullptr);
  int SelectedRoute() const;
  void SelectRoute(int id);

 signals:
  void SelectionChanged(int route_id);

 private:
  // The constructor's steps: the route list and its buttons (Draw, Duplicate, Delete); the
  // spacing, vertex, heading and snapping fields; what typing in them does; the selection
  // shared with the editor and the list.
  void AddListAndButtons(QVBoxLayout* layout);
  void AddFields(QVBoxLayout* layout);
  void ConnectFields();
  void ConnectSelection();
  void Rebuild();
  void ShowSelection();

  RouteDocument* document_;
  RouteEditor* editor_;
  QTreeWidget* tree_ = nullptr;
  QDoubleSpinBox* spacing_ = nullptr;
  QDoubleSpinBox* vertex_x_ = nullptr;
  QDoubleSpinBox* vertex_y_ = nullptr;
  QDoubleSpinBox* heading_ = nullptr;  // degrees counter-clockwise from east (route_heading.h)
  QLabel* vertex_label_ = nullptr;
  QPushButton* duplicate_ = nullptr;
  QPushButton* remove_ = nullptr;
  QCheckBox* snap_ = nullptr;
  bool rebuilding_ = false;
};

}  // namespace viewseq::widgets
