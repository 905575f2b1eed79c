#pragma once

#include <QImage>
#include <QWidget>
#include <optional>
#include <vector>

#include "widgets/image_browsing.h"
#include "widgets/image_loader.h"

class QLabel;
class QListWidget;
class QSlider;

namespace viewseq::widgets {

class ImageCanvas;

// Linked browsing (the Images dock): the acquisition image of a keyframe clicked on the map,
// the images that observed a clicked map point (thumbnails nearest first, the point marked in
// each) and a time scrubber, a slider over the acquisition run whose frame the map marks
// (FrameShown) and whose image is shown. Images are read and scaled in the background
// (ImageLoader), so scrubbing never waits for a file: the scrubber, the caption and the map
// marker follow at once, the image when it is read; frames passed while one is read are
// skipped, and the last one asked for is the one left shown. GUI thread only.
class ImageBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit ImageBrowser(QWidget* parent = nullptr);
  // Reads images with `read` (on the loader's thread) instead of ReadScaledImage.
  explicit ImageBrowser(ImageReadFunction read, QWidget* parent = nullptr);

  // Replaces the run the scrubber goes through (time order); keeps the shown frame when it
  // is still in the run.
  void SetRun(std::vector<RunFrame> run);
  const std::vector<RunFrame>& run() const { return run_; }
  // Moves the scrubber to the frame with this id and shows its image; false when the run has
  // no such frame.
  bool ShowFrame(int frame_id);
  // Shows the images that see map point `point_index` (the first one at full size, the point
  // marked), replacing the keyframe shown.
  void ShowPoint(int point_index, const Eigen::Vector3d& point_in_world,
                 std::vector<PointSighting> sightings);

  // For tests and the map marker: the frame id asked for (-1: none), its index in the run,
  // the frame whose image is shown (-1: none yet), the image shown (null when none or
  // unreadable), where the point is marked in it, the caption; whether an image or the
  // thumbnails are still being read.
  int current_frame() const { return current_id_; }
  int current_index() const;
  int shown_frame() const { return shown_id_; }
  QImage shown_image() const;
  std::optional<QPointF> shown_marker() const;
  QString caption() const;
  QSlider* scrubber() const { return slider_; }
  QListWidget* sightings() const { return list_; }
  bool loading() const { return loader_->busy(); }
  const ImageLoader* loader() const { return loader_; }

 signals:
  // The frame at this index of the run is the one browsed to (scrubber, keyframe click, a
  // sighting), at once; its image follows with ImageShown. -1 when none is.
  void FrameShown(int index_in_run);
  // The image of this frame arrived and is shown (null when unreadable).
  void ImageShown(int frame_id);

 private:
  void ShowIndex(int index);
  void ShowSighting(int row);
  void ClearImage();
  void OnLoaded(const LoadedImage& loaded);
  void OnThumbnails(std::uint64_t serial, const QList<QImage>& thumbnails);
  void UpdateTimeLabel();

  std::vector<RunFrame> run_;
  std::vector<PointSighting> seen_;
  int current_id_ = -1;
  int shown_id_ = -1;
  std::uint64_t image_serial_ = 0;      // the newest image request
  std::uint64_t thumbnail_serial_ = 0;  // the thumbnails of the list shown
  ImageLoader* loader_ = nullptr;
  bool moving_ = false;  // the scrubber is set by the program
  ImageCanvas* canvas_ = nullptr;
  QLabel* caption_ = nullptr;
  QLabel* time_ = nullptr;
  QSlider* slider_ = nullptr;
  QListWidget* list_ = nullptr;
};

}  // namespace viewseq::widgets
