#include "widgets/image_browser.h"

#include <QHBoxLayout>
#include <QImageReader>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>

namespace viewseq::widgets {
namespace {

// Reads an image, scaled down to at most `max_width` pixels wide (large photographs would
// make the scrubber slow); `scale` is the factor applied. Null when unreadable.
QImage ReadScaled(const QString& path, int max_width, double* scale) {
  QImageReader reader(path);
  reader.setAutoTransform(true);
  const QSize size = reader.size();
  *scale = 1.0;
  if (size.isValid() && size.width() > max_width) {
    *scale = static_cast<double>(max_width) / size.width();
    reader.setScaledSize(size * *scale);
  }
  return reader.read();
}

}  // namespace

// The image at the largest size that fits, and the marked point as a ring with a cross.
class ImageCanvas : public QWidget {
 public:
  explicit ImageCanvas(QWidget* parent) : QWidget(parent) {
    setMinimumSize(160, 90);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  }
  void Show(const QImage& image, std::optional<QPointF> marker) {
    image_ = image;
    marker_ = marker;
    update();
  }
  const QImage& image() const { return image_; }
  std::optional<QPointF> marker() const { return marker_; }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.fillRect(rect(), palette().color(QPalette::Dark));
    if (image_.isNull()) return;
    const QSize fitted = image_.size().scaled(size(), Qt::KeepAspectRatio);
    const QRect target(QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2),
                       fitted);
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    p.drawImage(target, image_);
    if (!marker_) return;
    const double s = static_cast<double>(fitted.width()) / image_.width();
    const QPointF at = target.topLeft() + QPointF(marker_->x() + 0.5, marker_->y() + 0.5) * s;
    p.setRenderHint(QPainter::Antialiasing);
    for (const auto& [colour, width] :
         {std::pair{QColor(0, 0, 0), 4.0}, {QColor(0, 240, 255), 2.0}}) {
      p.setPen(QPen(colour, width));
      p.drawEllipse(at, 9, 9);
      p.drawLine(at - QPointF(15, 0), at - QPointF(5, 0));
      p.drawLine(at + QPointF(5, 0), at + QPointF(15, 0));
      p.drawLine(at - QPointF(0, 15), at - QPointF(0, 5));
      p.drawLine(at + QPointF(0, 5), at + QPointF(0, 15));
    }
  }

 private:
  QImage image_;
  std::optional<QPointF> marker_;
};

ImageBrowser::ImageBrowser(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  caption_ =
      new QLabel(tr("Click a keyframe or a map point on the map to see its images; the slider runs "
                    "through the acquisition."),
                 this);
  caption_->setObjectName("ImageCaption");
  caption_->setWordWrap(true);
  layout->addWidget(caption_);
  auto* middle = new QHBoxLayout();
  canvas_ = new ImageCanvas(this);
  canvas_->setAccessibleName(tr("Acquisition image"));
  middle->addWidget(canvas_, 1);
  list_ = new QListWidget(this);
  list_->setObjectName("PointSightings");
  list_->setAccessibleName(tr("Images that observed the point"));
  list_->setToolTip(tr("The images that observed the clicked map point, nearest first"));
  list_->setViewMode(QListView::IconMode);
  list_->setFlow(QListView::TopToBottom);
  list_->setWrapping(false);
  list_->setIconSize(QSize(120, 60));
  list_->setMovement(QListView::Static);
  list_->setFixedWidth(150);
  list_->hide();
  middle->addWidget(list_);
  layout->addLayout(middle, 1);
  auto* bar = new QHBoxLayout();
  bar->addWidget(new QLabel(tr("Time"), this));
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setAccessibleName(tr("Acquisition time"));
  slider_->setToolTip(tr("Scrub through the acquisition run: the map marks the frame"));
  slider_->setEnabled(false);
  bar->addWidget(slider_, 1);
  time_ = new QLabel(this);
  time_->setMinimumWidth(
      time_->fontMetrics().horizontalAdvance(QStringLiteral("000 / 000  0000.0 s")));
  bar->addWidget(time_);
  layout->addLayout(bar);

  connect(slider_, &QSlider::valueChanged, this, [this](int value) {
    if (!moving_) ShowIndex(value);
  });
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (!moving_) ShowSighting(row);
  });
}

void ImageBrowser::SetRun(std::vector<RunFrame> run) {
  run_ = std::move(run);
  const int keep = current_id_;
  moving_ = true;
  slider_->setRange(0, std::max(0, static_cast<int>(run_.size()) - 1));
  slider_->setEnabled(!run_.empty());
  slider_->setPageStep(std::max(1, static_cast<int>(run_.size()) / 10));
  moving_ = false;
  current_id_ = -1;
  if (keep >= 0 && ShowFrame(keep)) return;
  canvas_->Show(QImage(), std::nullopt);
  UpdateTimeLabel();
  emit FrameShown(-1);
}

bool ImageBrowser::ShowFrame(int frame_id) {
  for (std::size_t i = 0; i < run_.size(); ++i) {
    if (run_[i].id != frame_id) continue;
    ShowIndex(static_cast<int>(i));
    return true;
  }
  return false;
}

int ImageBrowser::current_index() const {
  for (std::size_t i = 0; i < run_.size(); ++i) {
    if (run_[i].id == current_id_) return static_cast<int>(i);
  }
  return -1;
}

void ImageBrowser::ShowIndex(int index) {
  if (index < 0 || index >= static_cast<int>(run_.size())) return;
  const RunFrame& f = run_[index];
  seen_.clear();
  list_->clear();
  list_->hide();
  current_id_ = f.id;
  moving_ = true;
  slider_->setValue(index);
  moving_ = false;
  double scale = 1;
  const QImage image = ReadScaled(f.image_path, 2048, &scale);
  canvas_->Show(image, std::nullopt);
  caption_->setText((image.isNull()
                         ? tr("Frame %1: the image %2 cannot be read").arg(f.id).arg(f.image_path)
                         : tr("Frame %1 at (%2, %3) m, t = %4 s")
                               .arg(f.id)
                               .arg(f.position.x(), 0, 'f', 1)
                               .arg(f.position.y(), 0, 'f', 1)
                               .arg(f.timestamp, 0, 'f', 2)));
  UpdateTimeLabel();
  emit FrameShown(index);
}

void ImageBrowser::ShowPoint(int point_index, const Eigen::Vector3d& p,
                             std::vector<PointSighting> sightings) {
  seen_ = std::move(sightings);
  moving_ = true;
  list_->clear();
  for (const PointSighting& s : seen_) {
    double scale = 1;
    const QImage thumb = ReadScaled(s.image_path, 240, &scale);
    auto* item = new QListWidgetItem(
        QIcon(QPixmap::fromImage(thumb)),
        tr("frame %1, %2 m").arg(s.frame_id).arg(s.distance_m, 0, 'f', 1), list_);
    item->setToolTip(s.image_path);
  }
  moving_ = false;
  list_->setVisible(!seen_.empty());
  const QString where = tr("Map point %1 at (%2, %3, %4) m")
                            .arg(point_index)
                            .arg(p.x(), 0, 'f', 1)
                            .arg(p.y(), 0, 'f', 1)
                            .arg(p.z(), 0, 'f', 1);
  if (seen_.empty()) {
    current_id_ = -1;
    canvas_->Show(QImage(), std::nullopt);
    caption_->setText(tr("%1: no keyframe sees it").arg(where));
    emit FrameShown(-1);
    return;
  }
  caption_->setText(tr("%1: seen in %2 images (nearest first)").arg(where).arg(seen_.size()));
  list_->setCurrentRow(0);
  ShowSighting(0);
}

void ImageBrowser::ShowSighting(int row) {
  if (row < 0 || row >= static_cast<int>(seen_.size())) return;
  const PointSighting& s = seen_[row];
  double scale = 1;
  const QImage image = ReadScaled(s.image_path, 2048, &scale);
  canvas_->Show(image, QPointF(s.pixel.x() * scale, s.pixel.y() * scale));
  current_id_ = s.frame_id;
  const int index = current_index();
  if (index >= 0) {
    moving_ = true;
    slider_->setValue(index);
    moving_ = false;
  }
  UpdateTimeLabel();
  emit FrameShown(index);
}

void ImageBrowser::UpdateTimeLabel() {
  const int index = current_index();
  if (index < 0) {
    time_->setText(run_.empty() ? QString() : tr("%1 frames").arg(run_.size()));
    return;
  }
  time_->setText(tr("%1 / %2  %3 s")
                     .arg(index + 1)
                     .arg(run_.size())
                     .arg(run_[index].timestamp - run_.front().timestamp, 0, 'f', 1));
}

QImage ImageBrowser::shown_image() const { return canvas_->image(); }

std::optional<QPointF> ImageBrowser::shown_marker() const { return canvas_->marker(); }

QString ImageBrowser::caption() const { return caption_->text(); }

}  // namespace viewseq::widgets
