#pragma once

#include <QPixmap>
#include <QWidget>

#include "engine/package/route_package.h"

class QLabel;
class QTreeWidget;

namespace viewseq::widgets {

// The training views of an opened route package (.vsroute), location by location: one row per
// location (name, distance along the route, heading, turn), its views as thumbnails below it,
// and the selected view at full size beside the list. Read-only. GUI thread only.
class PackageViewsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PackageViewsPanel(QWidget* parent = nullptr);

  // Shows the views of `package` (decoded from its PNG entries; an entry that does not decode
  // is listed as such). Replaces what was shown.
  void ShowPackage(const RoutePackageContents& package);
  void Clear();

  int location_count() const;
  int view_count() const;  // views listed, decoded or not
  int decoded_view_count() const;
  // Selects view `view` of location `location` and shows it at full size; false when absent.
  bool SelectView(int location, int view);
  // The view shown at full size (null pixmap when none).
  QPixmap shown_view() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void ShowSelected();
  void FitPreview();

  QTreeWidget* tree_ = nullptr;
  QLabel* preview_ = nullptr;
  QLabel* caption_ = nullptr;
  QPixmap shown_;  // the selected view at its own size
  int views_ = 0;
  int decoded_ = 0;
};

}  // namespace viewseq::widgets
