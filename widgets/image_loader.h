#pragma once

#include <QImage>
#include <QList>
#include <QObject>
#include <QPointF>
#include <QString>
#include <QStringList>
#include <QThreadPool>
#include <cstdint>
#include <functional>
#include <optional>

namespace viewseq::widgets {

// An image read from a file and scaled down; `scale` is the factor applied (1 when the file
// was small enough). The image is null when the file cannot be read.
struct ScaledImage {
  QImage image;
  double scale = 1.0;
};

// Reads `path` scaled down to at most `max_width` pixels wide (large photographs would make
// the scrubber slow). Thread-safe; never throws.
ScaledImage ReadScaledImage(const QString& path, int max_width);

// How an ImageLoader reads a file: ReadScaledImage, unless a test slows reads down or counts
// them. Called on the loader's worker thread; must not throw.
using ImageReadFunction = std::function<ScaledImage(const QString& path, int max_width)>;

// One image the Images dock wants: the file, its largest width, and what the dock needs to
// show it when it arrives.
struct ImageRequest {
  QString path;
  int max_width = 2048;
  int frame_id = -1;
  std::optional<QPointF> marker_px;  // a point to mark, in the file's pixels
  std::uint64_t serial = 0;          // set by ImageLoader::Request, increasing
};

// A request and the image read for it.
struct LoadedImage {
  ImageRequest request;
  ScaledImage scaled;
};

// Reads images off the GUI thread, one at a time on a worker thread of its own (a busy
// global pool, where the jobs run, never delays an image), with a single waiting slot: a
// request made while a read runs replaces the waiting one, so scrubbing skips the frames it
// passed instead of queueing them and the newest request is always the last one read.
// Results arrive on the GUI thread in request order through Loaded. Thumbnail batches run on
// the same thread, in turn. GUI thread only; the read function runs on the worker.
class ImageLoader : public QObject {
  Q_OBJECT

 public:
  explicit ImageLoader(ImageReadFunction read = ReadScaledImage, QObject* parent = nullptr);
  // Waits for the running read.
  ~ImageLoader() override;

  // Reads `request.path` (now, or after the running read, replacing a waiting request);
  // returns the request's serial.
  std::uint64_t Request(ImageRequest request);
  // Drops the waiting request; the running one's result is not delivered.
  void Cancel();
  // Reads every path at most `max_width` wide; the images arrive, in the order of `paths`,
  // through ThumbnailsLoaded with the returned serial.
  std::uint64_t RequestThumbnails(const QStringList& paths, int max_width);

  // A read runs or waits, or a thumbnail batch is not delivered yet.
  bool busy() const { return running_ || waiting_.has_value() || thumbnail_batches_ > 0; }
  // Requests replaced in the waiting slot before they were read.
  std::uint64_t skipped() const { return skipped_; }

 signals:
  void Loaded(const viewseq::widgets::LoadedImage& image);
  void ThumbnailsLoaded(std::uint64_t serial, const QList<QImage>& images);

 private:
  void Start(ImageRequest request);

  ImageReadFunction read_;
  QThreadPool pool_;
  bool running_ = false;
  std::optional<ImageRequest> waiting_;
  int thumbnail_batches_ = 0;
  std::uint64_t next_serial_ = 1;
  std::uint64_t dropped_through_ = 0;  // results of requests up to this serial are dropped
  std::uint64_t skipped_ = 0;
};

}  // namespace viewseq::widgets
