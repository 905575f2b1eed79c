#include "widgets/package_views_panel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QPixmap>
#include <QSplitter>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "engine/geometry/rigid3d.h"

namespace viewseq::widgets {
namespace {

constexpr int kThumbnailWidthPx = 64;
constexpr int kViewRole = Qt::UserRole;  // the decoded view (QPixmap) of a view row

}  // namespace

PackageViewsPanel::PackageViewsPanel(QWidget* parent) : QWidget(parent) {
  tree_ = new QTreeWidget(this);
  tree_->setObjectName("PackageViewsTree");
  tree_->setColumnCount(2);
  tree_->setHeaderLabels({tr("Location"), tr("Where")});
  tree_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  tree_->setIconSize(QSize(kThumbnailWidthPx, kThumbnailWidthPx));
  tree_->setUniformRowHeights(false);

  preview_ = new QLabel(this);
  preview_->setObjectName("PackageViewPreview");
  preview_->setAlignment(Qt::AlignCenter);
  preview_->setMinimumSize(160, 120);
  preview_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  caption_ = new QLabel(this);
  caption_->setAlignment(Qt::AlignCenter);
  caption_->setWordWrap(true);
  auto* preview_box = new QWidget(this);
  auto* preview_layout = new QVBoxLayout(preview_box);
  preview_layout->setContentsMargins(0, 0, 0, 0);
  preview_layout->addWidget(preview_, 1);
  preview_layout->addWidget(caption_);

  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(tree_);
  splitter->addWidget(preview_box);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(splitter);

  connect(splitter, &QSplitter::splitterMoved, this, [this] { FitPreview(); });
  setMinimumWidth(300);
  connect(tree_, &QTreeWidget::currentItemChanged, this, [this] { ShowSelected(); });
  Clear();
}

void PackageViewsPanel::Clear() {
  tree_->clear();
  views_ = 0;
  decoded_ = 0;
  shown_ = QPixmap();
  preview_->setPixmap(QPixmap());
  preview_->setText(tr("No route package open"));
  caption_->clear();
}

void PackageViewsPanel::ShowPackage(const RoutePackageContents& package) {
  Clear();
  for (const PackageLocation& location : package.manifest.locations) {
    auto* row = new QTreeWidgetItem(tree_);
    row->setText(0, QString::fromStdString(location.name));
    const QString metres = QString::number(location.distance_along_route_m, 'f', 1);
    const QString degrees = QString::number(RadToDeg(location.heading_rad), 'f', 0);
    QString where = tr("%1 m, %2\u00b0").arg(metres, degrees);
    if (location.at_turn) where += tr(", turn");
    row->setText(1, where);
    row->setToolTip(1, tr("%1 m along the route, heading %2 degrees counter-clockwise from east")
                           .arg(metres, degrees));
    for (std::size_t v = 0; v < location.view_files.size(); ++v) {
      const std::string& entry = location.view_files[v];
      auto* item = new QTreeWidgetItem(row);
      item->setText(0, tr("view %1").arg(v + 1));
      item->setToolTip(0, QString::fromStdString(entry));
      ++views_;
      QImage image;
      const auto it = package.files.find(entry);
      if (it != package.files.end()) {
        image.loadFromData(reinterpret_cast<const uchar*>(it->second.data()),
                           static_cast<int>(it->second.size()), "PNG");
      }
      if (image.isNull()) {
        item->setText(1, tr("%1: not a readable PNG").arg(QString::fromStdString(entry)));
        continue;
      }
      ++decoded_;
      const QPixmap pixmap = QPixmap::fromImage(image);
      item->setIcon(0, QIcon(pixmap.scaledToWidth(kThumbnailWidthPx, Qt::SmoothTransformation)));
      item->setText(1, tr("%1x%2 px").arg(image.width()).arg(image.height()));
      item->setData(0, kViewRole, pixmap);
    }
  }
  tree_->expandAll();
  preview_->setText(tr("Select a view"));
  SelectView(0, 0);
}

int PackageViewsPanel::location_count() const { return tree_->topLevelItemCount(); }
int PackageViewsPanel::view_count() const { return views_; }
int PackageViewsPanel::decoded_view_count() const { return decoded_; }

bool PackageViewsPanel::SelectView(int location, int view) {
  QTreeWidgetItem* row = tree_->topLevelItem(location);
  if (!row || view < 0 || view >= row->childCount()) return false;
  tree_->setCurrentItem(row->child(view));
  return true;
}

QPixmap PackageViewsPanel::shown_view() const { return shown_; }

void PackageViewsPanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  FitPreview();
}

void PackageViewsPanel::FitPreview() {
  if (shown_.isNull()) return;
  // Views are small (the package camera's size): scale to the space, never below 1:1.
  const QSize room = preview_->size();
  const double scale = std::max(1.0, std::min(room.width() / double(shown_.width()),
                                              room.height() / double(shown_.height())));
  preview_->setPixmap(
      shown_.scaled(shown_.size() * scale, Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

void PackageViewsPanel::ShowSelected() {
  QTreeWidgetItem* item = tree_->currentItem();
  const QPixmap pixmap = item ? item->data(0, kViewRole).value<QPixmap>() : QPixmap();
  shown_ = pixmap;
  if (pixmap.isNull()) {
    preview_->setPixmap(QPixmap());
    preview_->setText(item && item->parent() ? item->text(1) : tr("Select a view"));
    caption_->clear();
    return;
  }
  FitPreview();
  caption_->setText(item->parent()->text(0) + " - " + item->text(0) + " (" + item->text(1) + ")");
}

}  // namespace viewseq::widgets
