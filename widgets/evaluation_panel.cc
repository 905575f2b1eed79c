#include "widgets/evaluation_panel.h"

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <mutex>

#include "engine/core/error.h"
#include "widgets/job_runner.h"
#include "widgets/widget_resources.h"

namespace viewseq::widgets {
namespace {

// A perceptual ramp from dark violet (0) through teal to yellow (1).
QColor BeliefColour(double v) {
  v = std::clamp(v, 0.0, 1.0);
  static const double kStops[5][3] = {{0.27, 0.00, 0.33},
                                      {0.23, 0.32, 0.55},
                                      {0.13, 0.57, 0.55},
                                      {0.37, 0.79, 0.38},
                                      {0.99, 0.91, 0.14}};
  const double x = v * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const double t = x - i;
  return QColor::fromRgbF(static_cast<float>(kStops[i][0] * (1 - t) + kStops[i + 1][0] * t),
                          static_cast<float>(kStops[i][1] * (1 - t) + kStops[i + 1][1] * t),
                          static_cast<float>(kStops[i][2] * (1 - t) + kStops[i + 1][2] * t));
}

QTableWidgetItem* Cell(const QString& text, bool right = true) {
  auto* item = new QTableWidgetItem(text);
  item->setTextAlignment(right ? (Qt::AlignRight | Qt::AlignVCenter)
                               : (Qt::AlignLeft | Qt::AlignVCenter));
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

QString Percent(double v) { return QString::number(v, 'f', 1); }

const PaperTableRow* PaperRow(const std::string& method) {
  for (const PaperTableRow& row : kPaperTableI) {
    if (method == row.method) return &row;
  }
  return nullptr;
}

}  // namespace

EvaluationFigures FiguresFromReport(const ExperimentReport& report) {
  EvaluationFigures figures;
  for (const Location& location : report.locations) {
    figures.location_names.push_back(location.id);
  }
  for (int m = 0; m < kViewMethodCount; ++m) {
    const MethodResult& result = report.methods[m];
    EvaluationFigures::Method method;
    method.name = ViewMethodName(static_cast<ViewMethod>(m));
    method.recognition_rate = result.metrics.recognition_rate;
    method.highest_score_rate = result.metrics.highest_score_rate;
    const std::size_t n = std::max(report.locations.size(), result.metrics.per_location.size());
    method.frames.assign(n, 0);
    method.recognised.assign(n, 0);
    method.highest.assign(n, 0);
    for (const LocationResult& l : result.metrics.per_location) {
      if (l.location < 0 || l.location >= static_cast<int>(n)) continue;
      method.frames[l.location] = l.inputs;
      method.recognised[l.location] = l.recognized;
      method.highest[l.location] = l.highest;
    }
    method.belief = result.beliefs;
    method.true_location = result.true_location;
    figures.methods.push_back(std::move(method));
  }
  if (figures.location_names.empty() && !figures.methods.empty()) {
    for (std::size_t l = 0; l < figures.methods.front().frames.size(); ++l) {
      figures.location_names.push_back("location " + std::to_string(l));
    }
  }
  return figures;
}

std::pair<EvaluationRunner, EvaluationExporter> MakeEvaluateRouteJob(
    RouteEvaluationSettings settings) {
  struct Shared {
    std::mutex mutex;
    std::shared_ptr<const ExperimentReport> report;
  };
  auto shared = std::make_shared<Shared>();
  EvaluationRunner runner = [settings = std::move(settings), shared](const Progress& progress) {
    auto report =
        std::make_shared<const ExperimentReport>(EvaluateRouteAndKeep(settings, progress));
    EvaluationFigures figures = FiguresFromReport(*report);
    std::lock_guard<std::mutex> lock(shared->mutex);
    shared->report = std::move(report);
    return figures;
  };
  EvaluationExporter exporter = [shared](const std::filesystem::path& folder) {
    std::shared_ptr<const ExperimentReport> report;
    {
      std::lock_guard<std::mutex> lock(shared->mutex);
      report = shared->report;
    }
    if (!report) throw IoError("no evaluation has finished yet");
    WriteEvaluationReportFiles(*report, folder);
  };
  return {std::move(runner), std::move(exporter)};
}

EvaluationPanel::EvaluationPanel(QWidget* parent) : QWidget(parent) {
  EnsureWidgetResources();
  jobs_ = new JobRunner(this);
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout();
  run_button_ = new QPushButton(QIcon(QStringLiteral(":/viewseq/icons/evaluate.svg")),
                                tr("Evaluate route"), this);
  cancel_button_ =
      new QPushButton(QIcon(QStringLiteral(":/viewseq/icons/cancel.svg")), tr("Cancel"), this);
  export_button_ = new QPushButton(tr("Export report..."), this);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setVisible(false);
  status_ = new QLabel(this);
  bar->addWidget(run_button_);
  bar->addWidget(cancel_button_);
  bar->addWidget(export_button_);
  bar->addWidget(progress_, 1);
  layout->addLayout(bar);
  layout->addWidget(status_);

  auto* top = new QHBoxLayout();
  table_ = new QTableWidget(0, 5, this);
  table_->setHorizontalHeaderLabels({tr("method"), tr("recognition rate %"),
                                     tr("highest-score rate %"), tr("paper: recognition %"),
                                     tr("paper: highest score %")});
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
  top->addWidget(table_, 1);
  layout->addLayout(top);

  auto* split = new QSplitter(Qt::Horizontal, this);
  locations_ = new QTableWidget(0, 1, split);
  locations_->verticalHeader()->setVisible(false);
  locations_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  auto* heat = new QWidget(split);
  auto* heat_layout = new QVBoxLayout(heat);
  heat_layout->setContentsMargins(0, 0, 0, 0);
  method_box_ = new QComboBox(heat);
  heat_layout->addWidget(method_box_);
  heat_map_ = new QLabel(heat);
  heat_map_->setAlignment(Qt::AlignCenter);
  heat_map_->setMinimumSize(240, 160);
  heat_layout->addWidget(heat_map_, 1);
  auto* heat_caption = new QLabel(
      tr("belief over time: rows = locations, columns = test frames; outlined cell = true "
         "location"),
      heat);
  heat_caption->setWordWrap(true);
  heat_layout->addWidget(heat_caption);
  split->addWidget(locations_);
  split->addWidget(heat);
  layout->addWidget(split, 1);

  connect(run_button_, &QPushButton::clicked, this, &EvaluationPanel::Run);
  connect(cancel_button_, &QPushButton::clicked, this, &EvaluationPanel::Cancel);
  connect(export_button_, &QPushButton::clicked, this, [this] { Export(); });
  connect(method_box_, &QComboBox::currentIndexChanged, this, [this](int m) {
    const QImage image = BeliefHeatMap(m);
    heat_map_->setPixmap(image.isNull() ? QPixmap() : QPixmap::fromImage(image));
  });
  ConnectJobs();
  SetRunner({});
  ShowFigures();
}

// The runner given by SetRunner may use what its owner keeps: wait for it.
EvaluationPanel::~EvaluationPanel() { jobs_->CancelAndWait(); }

bool EvaluationPanel::IsRunning() const { return jobs_->IsRunning(); }

void EvaluationPanel::SetRunner(EvaluationRunner runner, EvaluationExporter exporter) {
  runner_ = std::move(runner);
  exporter_ = std::move(exporter);
  run_button_->setEnabled(static_cast<bool>(runner_) && !IsRunning());
  cancel_button_->setEnabled(IsRunning());
  export_button_->setEnabled(static_cast<bool>(exporter_) && !figures_.methods.empty());
  if (!runner_) status_->setText(tr("Generate the route's views first: nothing to evaluate."));
}

void EvaluationPanel::SetFigures(EvaluationFigures figures) {
  figures_ = std::move(figures);
  ShowFigures();
}

void EvaluationPanel::Run() {
  if (IsRunning() || !runner_) return;
  run_button_->setEnabled(false);
  cancel_button_->setEnabled(true);
  export_button_->setEnabled(false);
  progress_->setValue(0);
  progress_->setVisible(true);
  status_->setText(tr("evaluating..."));
  jobs_->Run(tr("Evaluate route"), runner_, [this](EvaluationFigures figures) {
    figures_ = std::move(figures);
    ShowFigures();
    FinishRun(true, tr("evaluation finished"));
  });
}

void EvaluationPanel::Cancel() { jobs_->Cancel(); }

void EvaluationPanel::ConnectJobs() {
  connect(jobs_, &JobRunner::ProgressChanged, this, [this](double f, const QString& stage) {
    progress_->setValue(static_cast<int>(1000 * std::clamp(f, 0.0, 1.0)));
    progress_->setFormat(stage + QStringLiteral(" %p%"));
  });
  connect(jobs_, &JobRunner::Cancelled, this, [this] {
    FinishRun(false, QObject::tr("evaluation cancelled; the previous figures are kept"));
  });
  connect(jobs_, &JobRunner::Failed, this, [this](const QString&, const QString& message) {
    FinishRun(false, QObject::tr("evaluation failed: %1").arg(message));
  });
}

void EvaluationPanel::FinishRun(bool ok, const QString& message) {
  progress_->setVisible(false);
  status_->setText(message);
  run_button_->setEnabled(static_cast<bool>(runner_));
  cancel_button_->setEnabled(false);
  export_button_->setEnabled(static_cast<bool>(exporter_) && !figures_.methods.empty());
  emit Finished(ok, message);
}

void EvaluationPanel::Export(const QString& folder) {
  if (!exporter_) return;
  QString target = folder;
  if (target.isEmpty()) {
    target = QFileDialog::getExistingDirectory(this, tr("Export evaluation report"));
    if (target.isEmpty()) return;
  }
  try {
    exporter_(std::filesystem::path(target.toStdString()));
    status_->setText(tr("report written to %1").arg(target));
  } catch (const std::exception& e) {
    status_->setText(tr("export failed: %1").arg(QString::fromUtf8(e.what())));
  }
}

QString EvaluationPanel::TableText(int row, int column) const {
  const QTableWidgetItem* item = table_->item(row, column);
  return item ? item->text() : QString();
}

int EvaluationPanel::TableRowCount() const { return table_->rowCount(); }

QString EvaluationPanel::LocationText(int row, int column) const {
  const QTableWidgetItem* item = locations_->item(row, column);
  return item ? item->text() : QString();
}

QImage EvaluationPanel::BeliefHeatMap(int method) const {
  if (method < 0 || method >= static_cast<int>(figures_.methods.size())) return {};
  const EvaluationFigures::Method& m = figures_.methods[method];
  const int frames = static_cast<int>(m.belief.size());
  if (frames == 0) return {};
  int locations = 0;
  for (const auto& b : m.belief) locations = std::max(locations, static_cast<int>(b.size()));
  if (locations == 0) return {};
  // Cells are at least 4 px and the map at most ~600 px wide.
  const int cw = std::clamp(600 / frames, 4, 24);
  const int ch = std::clamp(240 / locations, 8, 24);
  QImage image(frames * cw, locations * ch, QImage::Format_RGB32);
  image.fill(Qt::black);
  QPainter painter(&image);
  for (int t = 0; t < frames; ++t) {
    // Colour scaled to the column's maximum so that the shape of the belief shows even when
    // it is spread.
    double column_max = 0;
    for (double v : m.belief[t]) column_max = std::max(column_max, v);
    for (int l = 0; l < static_cast<int>(m.belief[t].size()); ++l) {
      const double v = column_max > 0 ? m.belief[t][l] / column_max : 0.0;
      painter.fillRect(t * cw, l * ch, cw, ch, BeliefColour(v));
    }
    if (t < static_cast<int>(m.true_location.size()) && m.true_location[t] >= 0) {
      painter.setPen(QPen(Qt::white, 1));
      painter.setBrush(Qt::NoBrush);
      painter.drawRect(t * cw, m.true_location[t] * ch, cw - 1, ch - 1);
    }
  }
  return image;
}

void EvaluationPanel::ShowFigures() {
  table_->setRowCount(static_cast<int>(figures_.methods.size()));
  for (int r = 0; r < static_cast<int>(figures_.methods.size()); ++r) {
    const auto& m = figures_.methods[r];
    table_->setItem(r, 0, Cell(QString::fromStdString(m.name), false));
    table_->setItem(r, 1, Cell(Percent(m.recognition_rate)));
    table_->setItem(r, 2, Cell(Percent(m.highest_score_rate)));
    const PaperTableRow* paper = PaperRow(m.name);
    table_->setItem(r, 3, Cell(paper ? Percent(paper->recognition_rate) : QStringLiteral("-")));
    table_->setItem(r, 4, Cell(paper ? Percent(paper->highest_score_rate) : QStringLiteral("-")));
  }

  const int method_count = static_cast<int>(figures_.methods.size());
  locations_->clear();
  locations_->setColumnCount(1 + 2 * method_count);
  QStringList headers{tr("location")};
  for (const auto& m : figures_.methods) {
    headers << tr("%1 recognised").arg(QString::fromStdString(m.name))
            << tr("%1 highest").arg(QString::fromStdString(m.name));
  }
  locations_->setHorizontalHeaderLabels(headers);
  const int rows = static_cast<int>(figures_.location_names.size());
  locations_->setRowCount(rows);
  for (int l = 0; l < rows; ++l) {
    locations_->setItem(l, 0, Cell(QString::fromStdString(figures_.location_names[l]), false));
    for (int m = 0; m < method_count; ++m) {
      const auto& method = figures_.methods[m];
      const int frames = l < static_cast<int>(method.frames.size()) ? method.frames[l] : 0;
      const int recognised =
          l < static_cast<int>(method.recognised.size()) ? method.recognised[l] : 0;
      const int highest = l < static_cast<int>(method.highest.size()) ? method.highest[l] : 0;
      locations_->setItem(l, 1 + 2 * m, Cell(QStringLiteral("%1/%2").arg(recognised).arg(frames)));
      locations_->setItem(l, 2 + 2 * m, Cell(QStringLiteral("%1/%2").arg(highest).arg(frames)));
    }
  }
  locations_->resizeColumnsToContents();

  const int previous = method_box_->currentIndex();
  method_box_->blockSignals(true);
  method_box_->clear();
  for (const auto& m : figures_.methods) {
    method_box_->addItem(tr("belief over time: %1").arg(QString::fromStdString(m.name)));
  }
  method_box_->blockSignals(false);
  const int shown = method_count == 0 ? -1 : std::clamp(previous, 0, method_count - 1);
  method_box_->setCurrentIndex(shown);
  const QImage image = BeliefHeatMap(shown);
  heat_map_->setPixmap(image.isNull() ? QPixmap() : QPixmap::fromImage(image));
  export_button_->setEnabled(static_cast<bool>(exporter_) && !figures_.methods.empty() &&
                             !IsRunning());
}

}  // namespace viewseq::widgets
