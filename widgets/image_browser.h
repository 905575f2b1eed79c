#pragma once

#include <QImage>
#include <QWidget>
#include <optional>
#include <vector>

#include "widgets/image_browsing.h"

class QLabel;
class QListWidget;
class QSlider;

namespace viewseq::widgets {

class ImageCanvas;

// Linked browsing (the Images dock): the acquisition image of a keyframe clicked on the map,
// the images that observed a clicked map point (thumbnails nearest first, the point marked in
// each) and a time scrubber, a slider over the acquisition run whose frame the map marks
// (FrameShown) and whose image is shown. Images are read when shown. GUI thread only.
class ImageBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit ImageBrowser(QWidget* parent = nullptr);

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

  // For tests and the map marker: the frame id shown (-1: none), its index in the run, the
  // image shown (null when none or unreadable), where the point is marked in it, the caption.
  int current_frame() const { return current_id_; }
  int current_index() const;
  QImage shown_image() const;
  std::optional<QPointF> shown_marker() const;
  QString caption() const;
  QSlider* scrubber() const { return slider_; }
  QListWidget* sightings() const { return list_; }

 signals:
  // The frame at this index of the run is shown (scrubber, keyframe click, a sighting); -1
  // when none is.
  void FrameShown(int index_in_run);

 private:
  void ShowIndex(int index);
  void ShowSighting(int row);
  void UpdateTimeLabel();

  std::vector<RunFrame> run_;
  std::vector<PointSighting> seen_;
  int current_id_ = -1;
  bool moving_ = false;  // the scrubber is set by the program
  ImageCanvas* canvas_ = nullptr;
  QLabel* caption_ = nullptr;
  QLabel* time_ = nullptr;
  QSlider* slider_ = nullptr;
  QListWidget* list_ = nullptr;
};

}  // namespace viewseq::widgets
