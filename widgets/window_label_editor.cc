#include "widgets/window_label_editor.h"

#include <QButtonGroup>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QShortcut>
#include <QToolButton>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <algorithm>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/recognition/training_set.h"
#include "widgets/job_runner.h"
#include "widgets/view_comparison_canvas.h"
#include "widgets/widget_resources.h"

namespace viewseq::widgets {

// One click or one painted stroke: the windows touched and their classes before and after.
class SetWindowLabelsCommand : public QUndoCommand {
 public:
  SetWindowLabelsCommand(WindowLabelEditor* editor, std::vector<int> windows,
                         std::vector<ObjectClass> before, std::vector<ObjectClass> after,
                         bool already_applied)
      : editor_(editor),
        windows_(std::move(windows)),
        before_(std::move(before)),
        after_(std::move(after)),
        skip_first_redo_(already_applied) {
    setText(windows_.size() == 1
                ? QObject::tr("label window %1").arg(windows_[0])
                : QObject::tr("label %1 windows").arg(static_cast<int>(windows_.size())));
  }
  void undo() override { editor_->ApplyLabels(windows_, before_); }
  void redo() override {
    if (skip_first_redo_) {
      skip_first_redo_ = false;
      return;
    }
    editor_->ApplyLabels(windows_, after_);
  }

 private:
  WindowLabelEditor* editor_;
  std::vector<int> windows_;
  std::vector<ObjectClass> before_;
  std::vector<ObjectClass> after_;
  bool skip_first_redo_;
};

namespace {

QString ClassName(ObjectClass c) {
  const auto name = ObjectClassName(c);
  return QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size()));
}

QIcon SwatchIcon(const QColor& colour) {
  QPixmap pixmap(16, 16);
  pixmap.fill(Qt::transparent);
  QPainter painter(&pixmap);
  painter.setPen(QColor(30, 30, 30));
  painter.setBrush(colour.isValid() ? QBrush(colour) : QBrush(Qt::white, Qt::BDiagPattern));
  painter.drawRect(1, 1, 13, 13);
  return QIcon(pixmap);
}

}  // namespace

WindowLabelEditor::WindowLabelEditor(QWidget* parent) : QWidget(parent) {
  EnsureWidgetResources();
  undo_ = new QUndoStack(this);
  training_ = new JobRunner(this);
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout();
  palette_ = new QButtonGroup(this);
  palette_->setExclusive(true);
  const std::array<ObjectClass, 6> classes = {ObjectClass::kSky,      ObjectClass::kTree,
                                              ObjectClass::kBuilding, ObjectClass::kUniform,
                                              ObjectClass::kOther,    ObjectClass::kVoid};
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const ObjectClass c = classes[i];
    auto* button = new QToolButton(this);
    button->setCheckable(true);
    button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    button->setText(c == ObjectClass::kVoid ? tr("clear") : ClassName(c));
    button->setIcon(SwatchIcon(c == ObjectClass::kVoid ? QColor() : ObjectClassQColor(c)));
    button->setToolTip(tr("%1 (key %2)").arg(button->text()).arg(i + 1));
    button->setChecked(c == palette_class_);
    palette_->addButton(button, static_cast<int>(c));
    bar->addWidget(button);
    auto* shortcut = new QShortcut(QKeySequence(Qt::Key_1 + static_cast<int>(i)), this);
    shortcut->setContext(Qt::WidgetWithChildrenShortcut);
    connect(shortcut, &QShortcut::activated, this, [this, c] { SetPaletteClass(c); });
  }
  bar->addSpacing(12);
  auto* undo_button = new QToolButton(this);
  undo_button->setText(tr("Undo"));
  undo_button->setIcon(QIcon(QStringLiteral(":/viewseq/icons/undo.svg")));
  auto* redo_button = new QToolButton(this);
  redo_button->setText(tr("Redo"));
  redo_button->setIcon(QIcon(QStringLiteral(":/viewseq/icons/redo.svg")));
  bar->addWidget(undo_button);
  bar->addWidget(redo_button);
  bar->addStretch(1);
  train_button_ = new QPushButton(tr("Train recogniser"), this);
  cancel_button_ = new QPushButton(tr("Cancel"), this);
  cancel_button_->setEnabled(false);
  bar->addWidget(train_button_);
  bar->addWidget(cancel_button_);
  layout->addLayout(bar);

  canvas_ = new ViewCanvas(this);
  canvas_->SetMarkersVisible(false);
  canvas_->SetGridVisible(true);
  canvas_->SetPlaceholder(tr("open an image to label its windows"));
  layout->addWidget(canvas_, 1);
  auto* bottom = new QHBoxLayout();
  status_ = new QLabel(this);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setVisible(false);
  bottom->addWidget(status_, 1);
  bottom->addWidget(progress_);
  layout->addLayout(bottom);

  auto* undo_shortcut = new QShortcut(QKeySequence::Undo, this);
  undo_shortcut->setContext(Qt::WidgetWithChildrenShortcut);
  auto* redo_shortcut = new QShortcut(QKeySequence::Redo, this);
  redo_shortcut->setContext(Qt::WidgetWithChildrenShortcut);
  connect(undo_shortcut, &QShortcut::activated, undo_, &QUndoStack::undo);
  connect(redo_shortcut, &QShortcut::activated, undo_, &QUndoStack::redo);
  connect(undo_button, &QToolButton::clicked, undo_, &QUndoStack::undo);
  connect(redo_button, &QToolButton::clicked, undo_, &QUndoStack::redo);
  connect(palette_, &QButtonGroup::idClicked, this,
          [this](int id) { SetPaletteClass(static_cast<ObjectClass>(id)); });
  connect(canvas_, &ViewCanvas::WindowPainted, this, &WindowLabelEditor::OnPainted);
  connect(canvas_, &ViewCanvas::PaintFinished, this, &WindowLabelEditor::OnPaintFinished);
  connect(train_button_, &QPushButton::clicked, this, [this] { StartTraining(); });
  connect(cancel_button_, &QPushButton::clicked, this, &WindowLabelEditor::CancelTraining);
  ConnectTraining();
  RefreshCanvas();
}

void WindowLabelEditor::SetImage(const cv::Mat& image_bgr, std::vector<cv::Rect> windows,
                                 const std::filesystem::path& image_path) {
  image_ = image_bgr;
  image_path_ = image_path;
  grid_ = WindowGrid();
  windows_ = std::move(windows);
  labels_.assign(windows_.size(), ObjectClass::kVoid);
  undo_->clear();
  canvas_->SetImage(image_);
  canvas_->SetWindows(windows_);
  RefreshCanvas();
  emit LabelsChanged();
}

void WindowLabelEditor::SetImage(const cv::Mat& image_bgr, const WindowGrid& grid,
                                 const std::filesystem::path& image_path) {
  grid.Check();
  if (!grid.Fits(image_bgr.size())) {
    throw InputError(image_path.string(), 0, "size",
                     "image is " + std::to_string(image_bgr.cols) + "x" +
                         std::to_string(image_bgr.rows) + " but the grid is " + grid.ToString());
  }
  std::vector<cv::Rect> rects;
  for (int i = 0; i < grid.count(); ++i) rects.push_back(grid.WindowRect(i));
  SetImage(image_bgr, std::move(rects), image_path);
  grid_ = grid;
}

void WindowLabelEditor::OpenImage(const std::filesystem::path& image_path) {
  cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw IoError("cannot read image " + image_path.string());
  SetImage(image, WindowGrid(image.cols, image.rows, default_window_px_),
           std::filesystem::absolute(image_path));
}

int WindowLabelEditor::LabelledCount() const {
  return static_cast<int>(std::count_if(labels_.begin(), labels_.end(),
                                        [](ObjectClass c) { return c != ObjectClass::kVoid; }));
}

void WindowLabelEditor::SetPaletteClass(ObjectClass object_class) {
  palette_class_ = object_class;
  if (QAbstractButton* button = palette_->button(static_cast<int>(object_class))) {
    button->setChecked(true);
  }
  RefreshCanvas();
}

void WindowLabelEditor::AssignWindow(int window, ObjectClass object_class) {
  if (window < 0 || window >= static_cast<int>(labels_.size())) return;
  if (labels_[window] == object_class) return;
  undo_->push(new SetWindowLabelsCommand(this, {window}, {labels_[window]}, {object_class}, false));
}

void WindowLabelEditor::ApplyLabels(const std::vector<int>& windows,
                                    const std::vector<ObjectClass>& classes) {
  for (std::size_t i = 0; i < windows.size() && i < classes.size(); ++i) {
    if (windows[i] >= 0 && windows[i] < static_cast<int>(labels_.size())) {
      labels_[windows[i]] = classes[i];
    }
  }
  RefreshCanvas();
  emit LabelsChanged();
}

void WindowLabelEditor::OnPainted(int window) {
  if (window < 0 || window >= static_cast<int>(labels_.size())) return;
  if (labels_[window] == palette_class_) return;
  if (std::find(stroke_windows_.begin(), stroke_windows_.end(), window) != stroke_windows_.end()) {
    return;
  }
  stroke_windows_.push_back(window);
  stroke_before_.push_back(labels_[window]);
  ApplyLabels({window}, {palette_class_});
}

void WindowLabelEditor::OnPaintFinished() {
  if (stroke_windows_.empty()) return;
  std::vector<ObjectClass> after(stroke_windows_.size(), palette_class_);
  undo_->push(new SetWindowLabelsCommand(this, std::move(stroke_windows_),
                                         std::move(stroke_before_), std::move(after), true));
  stroke_windows_.clear();
  stroke_before_.clear();
}

void WindowLabelEditor::RefreshCanvas() {
  std::vector<QColor> tints;
  tints.reserve(labels_.size());
  for (ObjectClass c : labels_) {
    QColor colour = c == ObjectClass::kVoid ? QColor(0, 0, 0, 0) : ObjectClassQColor(c);
    if (c != ObjectClass::kVoid) colour.setAlpha(120);
    tints.push_back(colour);
  }
  canvas_->SetTints(std::move(tints));
  int counts[kObjectClassCount + 1] = {};
  for (ObjectClass c : labels_) ++counts[static_cast<int>(c)];
  QString text = image_.empty() ? tr("no image")
                                : tr("%1 of %2 windows labelled")
                                      .arg(LabelledCount())
                                      .arg(static_cast<int>(labels_.size()));
  for (ObjectClass c : kObjectClasses) {
    if (counts[static_cast<int>(c)] > 0) {
      text += QStringLiteral("  %1 %2").arg(ClassName(c)).arg(counts[static_cast<int>(c)]);
    }
  }
  text += tr("   painting: %1")
              .arg(palette_class_ == ObjectClass::kVoid ? tr("clear") : ClassName(palette_class_));
  status_->setText(text);
}

void WindowLabelEditor::Save(const std::filesystem::path& label_path) const {
  if (image_path_.empty()) {
    throw InputError(label_path.string(), 0, "image", "the labelled image has no file name");
  }
  if (grid_.window_px <= 0) {
    throw InputError(label_path.string(), 0, "grid",
                     "window-label files need a regular window grid");
  }
  WindowLabelFile file;
  if (std::filesystem::exists(label_path)) {
    file = WindowLabelFile::Read(label_path);
    if (!(file.grid == grid_)) {
      throw InputError(label_path.string(), 0, "grid",
                       "the file uses grid " + file.grid.ToString() + " but the image is cut by " +
                           grid_.ToString());
    }
  }
  file.grid = grid_;
  const std::filesystem::path folder =
      std::filesystem::absolute(label_path).parent_path().lexically_normal();
  const std::string name = std::filesystem::absolute(image_path_)
                               .lexically_normal()
                               .lexically_relative(folder)
                               .generic_string();
  file.images[name] = labels_;
  file.Write(label_path);
  last_saved_ = std::filesystem::absolute(label_path);
}

void WindowLabelEditor::Load(const std::filesystem::path& label_path) {
  const WindowLabelFile file = WindowLabelFile::Read(label_path);
  if (!file.grid.Fits(image_.size())) {
    throw InputError(label_path.string(), 0, "grid",
                     "grid " + file.grid.ToString() + " does not fit the image (" +
                         std::to_string(image_.cols) + "x" + std::to_string(image_.rows) + ")");
  }
  const std::filesystem::path folder =
      std::filesystem::absolute(label_path).parent_path().lexically_normal();
  const std::string name = std::filesystem::absolute(image_path_)
                               .lexically_normal()
                               .lexically_relative(folder)
                               .generic_string();
  const auto it = file.images.find(name);
  if (it == file.images.end()) {
    throw InputError(label_path.string(), 0, "images",
                     "no labels for image '" + name + "' in the file");
  }
  if (!(grid_ == file.grid)) {
    SetImage(image_, file.grid, image_path_);
  }
  labels_ = it->second;
  labels_.resize(windows_.size(), ObjectClass::kVoid);
  undo_->clear();
  RefreshCanvas();
  emit LabelsChanged();
}

void WindowLabelEditor::SetTrainingOptions(const RecogniserTrainingOptions& options) {
  training_options_ = options;
}

void WindowLabelEditor::StartTraining(const QStringList& label_files, const QString& model_path) {
  if (training_->IsRunning()) return;
  std::vector<std::filesystem::path> files;
  for (const QString& f : label_files) files.emplace_back(f.toStdString());
  if (files.empty() && !last_saved_.empty()) files.push_back(last_saved_);
  if (files.empty()) {
    status_->setText(tr("Save a window-label file first: training reads the saved labels."));
    emit TrainingFinished(false, status_->text());
    return;
  }
  RecogniserTrainingOptions options = training_options_;
  options.model_path = model_path.isEmpty() ? files.front().parent_path() / "object_model.svm"
                                            : std::filesystem::path(model_path.toStdString());
  train_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  progress_->setValue(0);
  progress_->setVisible(true);
  training_->Run(
      tr("Train recogniser"),
      [files, options](const Progress& progress) {
        return TrainRecogniserFromLabelFiles(files, options, progress);
      },
      [this](const RecogniserTrainingReport& report) {
        FinishTraining(true, QString::fromStdString(FormatTrainingReport(report)));
      });
}

void WindowLabelEditor::CancelTraining() { training_->Cancel(); }

void WindowLabelEditor::ConnectTraining() {
  connect(training_, &JobRunner::ProgressChanged, this, [this](double f, const QString& stage) {
    progress_->setValue(static_cast<int>(1000 * std::clamp(f, 0.0, 1.0)));
    progress_->setFormat(stage + QStringLiteral(" %p%"));
  });
  connect(training_, &JobRunner::Cancelled, this, [this] {
    FinishTraining(false, QObject::tr("training cancelled; nothing was written"));
  });
  connect(training_, &JobRunner::Failed, this, [this](const QString&, const QString& message) {
    FinishTraining(false, QObject::tr("training failed: %1").arg(message));
  });
}

void WindowLabelEditor::FinishTraining(bool ok, const QString& text) {
  train_button_->setEnabled(true);
  cancel_button_->setEnabled(false);
  progress_->setVisible(false);
  status_->setText(ok ? tr("recogniser trained") : text);
  emit TrainingFinished(ok, text);
}

}  // namespace viewseq::widgets
