#include "widgets/import_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "engine/core/error.h"
#include "engine/geometry/camera.h"
#include "engine/io/colmap_io.h"
#include "engine/mapping/colmap_map.h"

namespace viewseq::widgets {
namespace fs = std::filesystem;
namespace {

fs::path ToPath(const QString& s) { return fs::path(s.trimmed().toStdString()); }
QString ToQString(const fs::path& p) { return QString::fromStdString(p.string()); }

// The images of a COLMAP model as `viewseq import colmap` finds them.
fs::path ColmapImages(const ImportRequest& r) {
  if (!r.colmap_images.empty()) return r.colmap_images;
  std::error_code error;
  for (const fs::path& candidate : {r.source.parent_path().parent_path() / "images",
                                    r.source.parent_path() / "images", r.source / "images"}) {
    if (fs::is_directory(candidate, error)) return candidate;
  }
  return {};
}

}  // namespace

fs::path ImportRequest::ColmapMapFolder() const {
  return out.parent_path() / (out.filename().string() + "-map");
}

std::string ImportRequest::Problem() const {
  if (source.empty()) return "choose what to import (SOURCE)";
  if (out.empty()) return "choose the dataset folder to write";
  if (kind == "tum" && !options.camera) {
    return "TUM RGB-D folders hold no intrinsics: give the camera";
  }
  if (kind == "colmap" && ColmapImages(*this).empty()) {
    return "no images/ folder found near the COLMAP model";
  }
  try {
    options.Check();
  } catch (const OptionsError& e) {
    return e.what();
  }
  return "";
}

std::string RunImport(const ImportRequest& r, const Progress& progress) {
  const std::string problem = r.Problem();
  if (!problem.empty()) throw InputError(problem);
  if (r.kind == "colmap") {
    const ColmapImportReport report =
        ImportColmap(r.source, ColmapImages(r), r.out, r.ColmapMapFolder(), progress);
    return "imported " + std::to_string(report.images) + " images and " +
           std::to_string(report.points) + " points of the COLMAP model";
  }
  ImportReport report;
  if (r.kind == "images") {
    report = ImportImageFolder(r.source, r.out, r.options, progress);
  } else if (r.kind == "video") {
    report = ImportVideo(r.source, r.out, r.options, progress);
  } else if (r.kind == "euroc") {
    report = ImportEuroc(r.source, r.out, r.options, progress);
  } else if (r.kind == "tum") {
    report = ImportTumRgbd(r.source, r.out, r.options, progress);
  } else {
    throw InputError("unknown import kind '" + r.kind + "'");
  }
  return "imported " + std::to_string(report.frames_written) + " of " +
         std::to_string(report.frames_seen) + " frames";
}

ImportDialog::ImportDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Import data"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  layout->addLayout(form);
  kind_ = new QComboBox(this);
  kind_->addItem(tr("Folder of equirectangular images"), "images");
  kind_->addItem(tr("360 video (equirectangular)"), "video");
  kind_->addItem(tr("COLMAP model (text or binary)"), "colmap");
  kind_->addItem(tr("EuRoC / ASL folder"), "euroc");
  kind_->addItem(tr("TUM RGB-D folder"), "tum");
  form->addRow(tr("Kind:"), kind_);
  auto path_row = [this, form](const QString& label, QLineEdit** edit, bool folder_only) {
    auto* row = new QHBoxLayout;
    *edit = new QLineEdit(this);
    auto* browse = new QPushButton(tr("Browse..."), this);
    row->addWidget(*edit);
    row->addWidget(browse);
    form->addRow(label, row);
    QLineEdit* target = *edit;
    connect(browse, &QPushButton::clicked, this, [this, target, folder_only] {
      const bool file =
          !folder_only && (kind_->currentData().toString() == "video" || target != source_);
      const QString path = file ? QFileDialog::getOpenFileName(this, tr("Choose a file"))
                                : QFileDialog::getExistingDirectory(this, tr("Choose a folder"));
      if (!path.isEmpty()) target->setText(path);
    });
  };
  path_row(tr("Source:"), &source_, false);
  path_row(tr("Dataset folder to write:"), &out_, true);
  camera_ = new QLineEdit(this);
  camera_->setPlaceholderText(tr("equirectangular from the image size"));
  form->addRow(tr("Camera:"), camera_);
  path_row(tr("Odometry CSV:"), &odometry_, false);
  path_row(tr("GPS CSV:"), &gps_, false);
  auto spin = [this, form](const QString& label, double maximum, double value,
                           const QString& suffix) {
    auto* box = new QDoubleSpinBox(this);
    box->setRange(0, maximum);
    box->setDecimals(3);
    box->setValue(value);
    box->setSuffix(suffix);
    form->addRow(label, box);
    return box;
  };
  every_ = spin(tr("One frame every (0 = all):"), 3600, 0, tr(" s"));
  distance_ = spin(tr("Or one frame every (needs poses):"), 10000, 0, tr(" m"));
  start_time_ = spin(tr("Time of the first frame:"), 1e10, 0, tr(" s"));
  rate_ = spin(tr("Images per second:"), 1000, 1, tr(" Hz"));
  problem_ = new QLabel(this);
  problem_->setStyleSheet("color: #b00020");
  problem_->setWordWrap(true);
  layout->addWidget(problem_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Import"));
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, [this] {
    std::string problem;
    try {
      problem = request().Problem();
    } catch (const Error& e) {
      problem = e.what();  // a camera string that does not parse
    }
    problem_->setText(QString::fromStdString(problem));
    if (problem.empty()) accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(kind_, &QComboBox::currentIndexChanged, this, [this] { UpdateForKind(); });
  UpdateForKind();
}

void ImportDialog::UpdateForKind() {
  const QString kind = kind_->currentData().toString();
  const bool sequence = kind != "colmap";
  for (QWidget* w : std::initializer_list<QWidget*>{camera_, odometry_, gps_, every_, distance_}) {
    w->setEnabled(sequence);
  }
  start_time_->setEnabled(kind == "images" || kind == "video");
  rate_->setEnabled(kind == "images");
  camera_->setPlaceholderText(kind == "tum" ? tr("required, e.g. pinhole:640x480:fx=..,fy=..")
                                            : tr("equirectangular from the image size"));
}

ImportRequest ImportDialog::request() const {
  ImportRequest r;
  r.kind = kind_->currentData().toString().toStdString();
  r.source = ToPath(source_->text());
  r.out = ToPath(out_->text());
  if (!r.source.empty()) r.source = fs::absolute(r.source);
  if (!r.out.empty()) r.out = fs::absolute(r.out);
  if (r.kind != "colmap") {
    if (!camera_->text().trimmed().isEmpty()) {
      r.options.camera = Camera::Parse(camera_->text().trimmed().toStdString());
    }
    r.options.odometry = ToPath(odometry_->text());
    r.options.gps = ToPath(gps_->text());
    r.options.every_s = every_->value();
    r.options.every_m = distance_->value();
    r.options.start_time_s = start_time_->value();
    r.options.rate_hz = rate_->value() > 0 ? rate_->value() : 1;
  }
  return r;
}

void ImportDialog::SetRequest(const ImportRequest& r) {
  kind_->setCurrentIndex(std::max(0, kind_->findData(QString::fromStdString(r.kind))));
  source_->setText(ToQString(r.source));
  out_->setText(ToQString(r.out));
  camera_->setText(r.options.camera ? QString::fromStdString(r.options.camera->ToString())
                                    : QString());
  odometry_->setText(ToQString(r.options.odometry));
  gps_->setText(ToQString(r.options.gps));
  every_->setValue(r.options.every_s);
  distance_->setValue(r.options.every_m);
  start_time_->setValue(r.options.start_time_s);
  rate_->setValue(r.options.rate_hz);
}

}  // namespace viewseq::widgets
