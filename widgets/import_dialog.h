#pragma once

#include <QDialog>
#include <filesystem>
#include <string>

#include "engine/core/progress.h"
#include "engine/io/sequence_import.h"

class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QLabel;

namespace viewseq::widgets {

// What File > Import... asks for: the same as `viewseq import KIND SOURCE --out DATASET`.
struct ImportRequest {
  std::string kind = "images";  // colmap, euroc, tum, images, video
  std::filesystem::path source;
  std::filesystem::path out;
  std::filesystem::path colmap_images;  // colmap: the images folder (empty: PROJECT/images)
  SequenceImportOptions options;

  // The map folder a COLMAP import also writes: `<out>-map` beside the dataset.
  std::filesystem::path ColmapMapFolder() const;
  // A problem that stops the import before it starts ("" when none): a missing source or
  // output, TUM without a camera, no images folder found for a COLMAP model.
  std::string Problem() const;
};

// Runs the import on the calling thread (the studio calls it on its job worker) through the
// engine importers; returns a one-line summary. Throws what they throw.
std::string RunImport(const ImportRequest& request, const Progress& progress);

// The File > Import... dialog: kind, source, output folder and the importers' options.
class ImportDialog : public QDialog {
  Q_OBJECT

 public:
  explicit ImportDialog(QWidget* parent = nullptr);

  ImportRequest request() const;
  void SetRequest(const ImportRequest& request);

 private:
  void UpdateForKind();

  QComboBox* kind_ = nullptr;
  QLineEdit* source_ = nullptr;
  QLineEdit* out_ = nullptr;
  QLineEdit* camera_ = nullptr;
  QLineEdit* odometry_ = nullptr;
  QLineEdit* gps_ = nullptr;
  QDoubleSpinBox* every_ = nullptr;
  QDoubleSpinBox* distance_ = nullptr;
  QDoubleSpinBox* start_time_ = nullptr;
  QDoubleSpinBox* rate_ = nullptr;
  QLabel* problem_ = nullptr;
};

}  // namespace viewseq::widgets
