#pragma once

#include <QWidget>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/object_class.h"

class QButtonGroup;
class QLabel;
class QUndoStack;

namespace viewseq::widgets {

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
  // Reads an image and lays the recogniser's default window grid over it. Throws IoError.
  void OpenImage(const std::filesystem::path& image_path);

  const std::vector<ObjectClass>& labels() const { return labels_; }
  const std::vector<cv::Rect>& windows() const { return windows_; }
  const std::filesystem::path& image_path() const { return image_path_; }
  ObjectClass PaletteClass() const { return palette_class_; }
  QUndoStack* undoStack() const { return undo_; }
  ViewCanvas* canvas() const { return canvas_; }
  int LabelledCount() const;

  // Writes the window-label file atomically (engine/recognition's format). Throws IoError.
  void Save(const std::filesystem::path& label_path) const;
  // Reads labels for the current image from a window-label file. Throws InputError when the
  // file does not match the image's grid.
  void Load(const std::filesystem::path& label_path);

  // Sets one window through the undo stack (as a click does).
  void AssignWindow(int window, ObjectClass object_class);

 public slots:
  void SetPaletteClass(viewseq::ObjectClass object_class);

 signals:
  void LabelsChanged();

 private:
  friend class SetWindowLabelsCommand;
  void ApplyLabels(const std::vector<int>& windows, const std::vector<ObjectClass>& classes);
  void OnPainted(int window);
  void OnPaintFinished();
  void RefreshCanvas();

  cv::Mat image_;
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
};

// Per-class figures of a trained object recogniser, as the training job reports them.
struct RecogniserTrainingReport {
  struct ClassFigures {
    ObjectClass object_class = ObjectClass::kVoid;
    int windows = 0;  // labelled windows of this class in the evaluation split
    int correct = 0;
    double accuracy = 0;  // correct / windows, 0..1
  };
  int images = 0;
  int training_windows = 0;
  int evaluation_windows = 0;
  double overall_accuracy = 0;
  std::vector<ClassFigures> classes;
  std::filesystem::path model_path;  // where the trained recogniser was saved (if any)
};

// Formats the report as plain text lines (the job's report dialog and the log).
std::string FormatTrainingReport(const RecogniserTrainingReport& report);

}  // namespace viewseq::widgets
