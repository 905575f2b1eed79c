#pragma once

#include <QWidget>

#include "widgets/route_document.h"

class QTreeWidget;
class QTreeWidgetItem;
class QDoubleSpinBox;
class QCheckBox;

namespace viewseq::widgets {

class RouteEditor;

// The route list: one row per route with its visibility, name (editable in place), length and
// location count; buttons to add (draw), duplicate, delete; the spacing of the selected route
// and the snapping toggle of the draw tool. GUI thread only.
class RouteListPanel : public QWidget {
  Q_OBJECT

 public:
  RouteListPanel(RouteDocument* document, RouteEditor* editor, QWidget* parent = nullptr);
  int SelectedRoute() const;
  void SelectRoute(int id);

 signals:
  void SelectionChanged(int route_id);

 private:
  void Rebuild();

  RouteDocument* document_;
  RouteEditor* editor_;
  QTreeWidget* tree_ = nullptr;
  QDoubleSpinBox* spacing_ = nullptr;
  QCheckBox* snap_ = nullptr;
  bool rebuilding_ = false;
};

}  // namespace viewseq::widgets
