#pragma once

#include <QWidget>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/progress.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/route_evaluation.h"

class QLabel;
class QPushButton;
class QProgressBar;
class QTableWidget;
class QComboBox;

namespace viewseq::widgets {

class JobRunner;

// What the evaluation panel shows: Table I, per-location results and beliefs over time.
struct EvaluationFigures {
  struct Method {
    std::string name;               // "actual", "proposed", "scaling"
    double recognition_rate = 0;    // % of test frames whose true location has non-zero belief
    double highest_score_rate = 0;  // % of test frames whose true location has the top belief
    // Per location: frames tested, frames recognised, frames with the highest belief.
    std::vector<int> frames;
    std::vector<int> recognised;
    std::vector<int> highest;
    // belief[t][l]: normalised belief of location l after test frame t.
    std::vector<std::vector<double>> belief;
    std::vector<int> true_location;  // per test frame
  };
  std::vector<std::string> location_names;
  std::vector<Method> methods;
};

// The paper's Table I (recognition rate, highest-score rate in %), for comparison.
struct PaperTableRow {
  const char* method;
  double recognition_rate;
  double highest_score_rate;
};
inline constexpr PaperTableRow kPaperTableI[] = {
    {"actual", 100.0, 95.0}, {"proposed", 100.0, 88.3}, {"scaling", 71.3, 63.3}};

// The panel's job: runs on the JobRunner's worker and returns the figures to show.
using EvaluationRunner = std::function<EvaluationFigures(const Progress& progress)>;
// Writes the report files of the last run into a folder (atomic). Throws IoError.
using EvaluationExporter = std::function<void(const std::filesystem::path& folder)>;

// The panel's figures from an experiment or EvaluateRoute report (engine/localization).
EvaluationFigures FiguresFromReport(const ExperimentReport& report);

// A runner and exporter pair for the panel over the engine's Evaluate job
// (EvaluateRouteAndKeep, engine/pipeline/route_evaluation.h): the runner runs it and keeps the
// last report for the exporter, which writes its report files (WriteEvaluationReportFiles).
std::pair<EvaluationRunner, EvaluationExporter> MakeEvaluateRouteJob(
    RouteEvaluationSettings settings);

// Runs the localization evaluation of the current route as a cancellable job (a JobRunner of
// its own, so its progress and Cancel are in the panel) and shows
// Table I (actual, proposed, scaling) beside the paper's figures, the per-location results
// and the belief over time of each method as a heat map; exports the report. GUI thread.
class EvaluationPanel : public QWidget {
  Q_OBJECT

 public:
  explicit EvaluationPanel(QWidget* parent = nullptr);
  ~EvaluationPanel() override;

  void SetRunner(EvaluationRunner runner, EvaluationExporter exporter = {});
  // Shows figures without running (a loaded report).
  void SetFigures(EvaluationFigures figures);
  const EvaluationFigures& figures() const { return figures_; }
  bool IsRunning() const;

  // Table I as displayed: the text of cell (row, column); rows are methods in report order,
  // columns: method, recognition, highest score, paper recognition, paper highest score.
  QString TableText(int row, int column) const;
  int TableRowCount() const;
  // Per-location table as displayed.
  QString LocationText(int row, int column) const;
  // The heat map of one method (rows = locations, columns = test frames), as drawn.
  QImage BeliefHeatMap(int method) const;

 public slots:
  // Starts the runner as a job; progress and Cancel are shown in the panel.
  void Run();
  void Cancel();
  // Asks for a folder and exports; or exports to `folder` when given. Shows errors.
  void Export(const QString& folder = {});

 signals:
  void Finished(bool ok, const QString& message);

 private:
  void ShowFigures();
  void ConnectJobs();
  void FinishRun(bool ok, const QString& message);

  EvaluationRunner runner_;
  EvaluationExporter exporter_;
  EvaluationFigures figures_;
  JobRunner* jobs_ = nullptr;
  QPushButton* run_button_ = nullptr;
  QPushButton* cancel_button_ = nullptr;
  QPushButton* export_button_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTableWidget* locations_ = nullptr;
  QComboBox* method_box_ = nullptr;
  QLabel* heat_map_ = nullptr;
};

}  // namespace viewseq::widgets
