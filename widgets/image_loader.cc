#include "widgets/image_loader.h"

#include <QFutureWatcher>
#include <QImageReader>
#include <utility>

#include <QtConcurrent/QtConcurrentRun>

namespace viewseq::widgets {

ScaledImage ReadScaledImage(const QString& path, int max_width) {
  QImageReader reader(path);
  reader.setAutoTransform(true);
  const QSize size = reader.size();
  ScaledImage out;
  if (size.isValid() && size.width() > max_width) {
    out.scale = static_cast<double>(max_width) / size.width();
    reader.setScaledSize(size * out.scale);
  }
  out.image = reader.read();
  return out;
}

ImageLoader::ImageLoader(ImageReadFunction read, QObject* parent)
    : QObject(parent), read_(std::move(read)) {
  pool_.setMaxThreadCount(1);
}

ImageLoader::~ImageLoader() { pool_.waitForDone(); }

std::uint64_t ImageLoader::Request(ImageRequest request) {
  request.serial = next_serial_++;
  const std::uint64_t serial = request.serial;
  if (!running_) {
    Start(std::move(request));
    return serial;
  }
  if (waiting_) ++skipped_;
  waiting_ = std::move(request);
  return serial;
}

void ImageLoader::Cancel() {
  waiting_.reset();
  dropped_through_ = next_serial_ - 1;
}

void ImageLoader::Start(ImageRequest request) {
  running_ = true;
  auto* watcher = new QFutureWatcher<LoadedImage>(this);
  connect(watcher, &QFutureWatcher<LoadedImage>::finished, this, [this, watcher] {
    const LoadedImage result = watcher->result();
    watcher->deleteLater();
    running_ = false;
    if (waiting_) {
      ImageRequest next = std::move(*waiting_);
      waiting_.reset();
      Start(std::move(next));
    }
    if (result.request.serial > dropped_through_) emit Loaded(result);
  });
  watcher->setFuture(QtConcurrent::run(&pool_, [read = read_, request = std::move(request)] {
    LoadedImage out;
    out.request = request;
    out.scaled = read(request.path, request.max_width);
    return out;
  }));
}

std::uint64_t ImageLoader::RequestThumbnails(const QStringList& paths, int max_width) {
  const std::uint64_t serial = next_serial_++;
  ++thumbnail_batches_;
  auto* watcher = new QFutureWatcher<QList<QImage>>(this);
  connect(watcher, &QFutureWatcher<QList<QImage>>::finished, this, [this, watcher, serial] {
    const QList<QImage> images = watcher->result();
    watcher->deleteLater();
    --thumbnail_batches_;
    if (serial > dropped_through_) emit ThumbnailsLoaded(serial, images);
  });
  watcher->setFuture(QtConcurrent::run(&pool_, [read = read_, paths, max_width] {
    QList<QImage> images;
    for (const QString& path : paths) images.push_back(read(path, max_width).image);
    return images;
  }));
  return serial;
}

}  // namespace viewseq::widgets
