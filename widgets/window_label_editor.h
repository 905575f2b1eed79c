#pragma once

#include <QStringList>
#include <QWidget>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/object_class.h"
#include "engine/core/progress.h"
#include "engine/pipeline/train_recogniser.h"
#include "engine/recognition/window_grid.h"

class QButtonGroup;
class QLabel;
class QProgressBar;
class QPushButton;
class QUndoStack;

namespace viewseq::widgets {

class JobRunner;
class ViewCanvas;

// Window labelling for real images without label images: shows the recognition window grid
// over an image; the user assigns classes by clicking windows or painting over them with
// the palette's class; every change is undoable (QUndoStack, one command per click or
// stroke). Saves the window-label file the object recogniser trains from (engine/recognition
// format, docs/formats.md). GUI thread only.
class WindowLabelEditor : public QWidget {
  Q_OBJECT

 public:
  explicit WindowLabelEditor(QWidget* parent = nullptr);

  // Shows an image with the given grid of windows (image pixels); all windows start void.
  void SetImage(const cv::Mat& image_bgr, std::vector<cv::Rect> windows,
                const std::filesystem::path& image_path = {});
  // Shows an image cut by a recognition window grid (engine/recognition/window_grid.h).
  void SetImage(const cv::Mat& image_bgr, const WindowGrid& grid,
                const std::filesystem::path& image_path = {});
  // Reads an image and lays a grid of `DefaultWindowPx()` windows over it. Throws IoError.
  void OpenImage(const std::filesystem::path& image_path);
  void SetDefaultWindowPx(int window_px) { default_window_px_ = window_px; }
  int DefaultWindowPx() const { return default_window_px_; }
  // The grid of the current image (window_px 0 when the windows were given as rectangles).
  const WindowGrid& grid() const { return grid_; }

  const std::vector<ObjectClass>& labels() const { return labels_; }
  const std::vector<cv::Rect>& windows() const { return windows_; }
  const std::filesystem::path& image_path() const { return image_path_; }
  ObjectClass PaletteClass() const { return palette_class_; }
  QUndoStack* undoStack() const { return undo_; }
  ViewCanvas* canvas() const { return canvas_; }
  int LabelledCount() const;

  // Writes the current image's labels into a window-label file (engine/recognition's
  // WindowLabelFile), keeping the other images of an existing file; the image is named
  // relative to the file's folder. Atomic. Throws InputError when the image has no path or
  // the existing file uses another grid, IoError.
  void Save(const std::filesystem::path& label_path) const;
  // Reads labels for the current image from a window-label file. Throws InputError when the
  // file does not match the image's grid.
  void Load(const std::filesystem::path& label_path);

  // Sets one window through the undo stack (as a click does).
  void AssignWindow(int window, ObjectClass object_class);

 public slots:
  void SetPaletteClass(viewseq::ObjectClass object_class);
  // The training settings (RecogniserTrainingOptionsFor the project's tree); the model path
  // is chosen per run. The library defaults until set.
  void SetTrainingOptions(const RecogniserTrainingOptions& options);
  // Runs the engine's TrainRecogniserFromLabelFiles as a JobRunner job with progress and
  // Cancel in the editor; `label_files` empty = the file last saved; the model goes to
  // `model_path`, else beside the first file (object_model.svm). The report is shown and
  // emitted.
  void StartTraining(const QStringList& label_files = {}, const QString& model_path = {});
  void CancelTraining();

 signals:
  void LabelsChanged();
  void TrainingFinished(bool ok, const QString& report);

 private:
  friend class SetWindowLabelsCommand;
  void ApplyLabels(const std::vector<int>& windows, const std::vector<ObjectClass>& classes);
  void OnPainted(int window);
  void OnPaintFinished();
  void RefreshCanvas();
  void ConnectTraining();
  void FinishTraining(bool ok, const QString& text);

  cv::Mat image_;
  WindowGrid grid_;
  int default_window_px_ = 20;
  std::filesystem::path image_path_;
  std::vector<cv::Rect> windows_;
  std::vector<ObjectClass> labels_;
  ObjectClass palette_class_ = ObjectClass::kTree;
  std::vector<int> stroke_windows_;
  std::vector<ObjectClass> stroke_before_;
  ViewCanvas* canvas_ = nullptr;
  QUndoStack* undo_ = nullptr;
  QButtonGroup* palette_ = nullptr;
  QLabel* status_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* train_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  mutable std::filesystem::path last_saved_;
  RecogniserTrainingOptions training_options_;
  JobRunner* training_ = nullptr;
};

}  // namespace viewseq::widgets
