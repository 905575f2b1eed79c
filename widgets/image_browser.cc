#include "widgets/image_browser.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>

namespace viewseq::widgets {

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

ImageBrowser::ImageBrowser(QWidget* parent) : ImageBrowser(ReadScaledImage, parent) {}

ImageBrowser::ImageBrowser(ImageReadFunction read, QWidget* parent)
    : QWidget(parent), loader_(new ImageLoader(std::move(read), this)) {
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
  connect(loader_, &ImageLoader::Loaded, this, &ImageBrowser::OnLoaded);
  connect(loader_, &ImageLoader::ThumbnailsLoaded, this, &ImageBrowser::OnThumbnails);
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
  ClearImage();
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
  thumbnail_serial_ = 0;
  list_->clear();
  list_->hide();
  current_id_ = f.id;
  moving_ = true;
  slider_->setValue(index);
  moving_ = false;
  ImageRequest request;
  request.path = f.image_path;
  request.frame_id = f.id;
  image_serial_ = loader_->Request(request);
  caption_->setText(tr("Frame %1 at (%2, %3) m, t = %4 s")
                        .arg(f.id)
                        .arg(f.position.x(), 0, 'f', 1)
                        .arg(f.position.y(), 0, 'f', 1)
                        .arg(f.timestamp, 0, 'f', 2));
  UpdateTimeLabel();
  emit FrameShown(index);
}

void ImageBrowser::ShowPoint(int point_index, const Eigen::Vector3d& p,
                             std::vector<PointSighting> sightings) {
  seen_ = std::move(sightings);
  moving_ = true;
  list_->clear();
  QStringList paths;
  for (const PointSighting& s : seen_) {
    auto* item = new QListWidgetItem(
        tr("frame %1, %2 m").arg(s.frame_id).arg(s.distance_m, 0, 'f', 1), list_);
    item->setToolTip(s.image_path);
    paths.push_back(s.image_path);
  }
  moving_ = false;
  list_->setVisible(!seen_.empty());
  const QString where = tr("Map point %1 at (%2, %3, %4) m")
                            .arg(point_index)
                            .arg(p.x(), 0, 'f', 1)
                            .arg(p.y(), 0, 'f', 1)
                            .arg(p.z(), 0, 'f', 1);
  if (seen_.empty()) {
    thumbnail_serial_ = 0;
    current_id_ = -1;
    ClearImage();
    caption_->setText(tr("%1: no keyframe sees it").arg(where));
    emit FrameShown(-1);
    return;
  }
  caption_->setText(tr("%1: seen in %2 images (nearest first)").arg(where).arg(seen_.size()));
  moving_ = true;
  list_->setCurrentRow(0);
  moving_ = false;
  ShowSighting(0);  // first, so that the image is read before the thumbnails
  thumbnail_serial_ = loader_->RequestThumbnails(paths, 240);
}

void ImageBrowser::ShowSighting(int row) {
  if (row < 0 || row >= static_cast<int>(seen_.size())) return;
  const PointSighting& s = seen_[row];
  ImageRequest request;
  request.path = s.image_path;
  request.frame_id = s.frame_id;
  request.marker_px = QPointF(s.pixel.x(), s.pixel.y());
  image_serial_ = loader_->Request(request);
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

void ImageBrowser::ClearImage() {
  loader_->Cancel();
  shown_id_ = -1;
  canvas_->Show(QImage(), std::nullopt);
}

// Every image that arrives is shown, also one the scrubber has passed since it was asked for
// (the loader reads them in order and skips the waiting ones, so the newest comes last):
// while scrubbing the picture keeps moving instead of waiting for the scrubber to stop.
void ImageBrowser::OnLoaded(const LoadedImage& loaded) {
  const ImageRequest& r = loaded.request;
  const double scale = loaded.scaled.scale;
  std::optional<QPointF> marker;
  if (r.marker_px) marker = QPointF(r.marker_px->x() * scale, r.marker_px->y() * scale);
  canvas_->Show(loaded.scaled.image, marker);
  shown_id_ = r.frame_id;
  if (r.serial == image_serial_ && loaded.scaled.image.isNull() && !r.marker_px) {
    caption_->setText(tr("Frame %1: the image %2 cannot be read").arg(r.frame_id).arg(r.path));
  }
  emit ImageShown(r.frame_id);
}

void ImageBrowser::OnThumbnails(std::uint64_t serial, const QList<QImage>& thumbnails) {
  if (serial != thumbnail_serial_) return;
  for (int row = 0; row < list_->count() && row < thumbnails.size(); ++row) {
    list_->item(row)->setIcon(QIcon(QPixmap::fromImage(thumbnails[row])));
  }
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
