// Tests of the evaluation panel: it shows the figures of the report its job produced (Table I
// beside the paper's, per-location results, belief heat maps), keeps them on failure and
// cancel, and exports the report files.
#include "widgets/evaluation_panel.h"

#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <atomic>

#include <unistd.h>

#include "engine/core/error.h"
#include "tests/widgets/inspection_test_util.h"

namespace viewseq::widgets {
namespace {

// A small report as the engine builds it: three methods over four locations, two inputs each.
ExperimentReport SmallReport() {
  ExperimentReport report;
  report.complete = true;
  for (int l = 0; l < 4; ++l) {
    Location location;
    location.id = "P" + std::to_string(l);
    location.position_index = l;
    report.locations.push_back(location);
  }
  const double spread[3] = {0.0, 0.2, 0.6};
  for (int m = 0; m < 3; ++m) {
    MethodResult& result = report.methods[m];
    result.method = static_cast<ViewMethod>(m);
    for (int l = 0; l < 4; ++l) {
      for (int i = 0; i < 2; ++i) {
        std::vector<double> belief(4, spread[m] / 3.0);
        // Scaling puts its belief on the wrong location for locations 2 and 3, and once has
        // none left for the true one.
        const int peak = (m == 2 && l >= 2) ? (l + 1) % 4 : l;
        belief[peak] = 1.0 - spread[m];
        if (m == 2 && l == 3 && i == 1) belief[l] = 0.0;
        result.beliefs.push_back(belief);
        result.true_location.push_back(l);
      }
    }
    result.metrics = ComputeLocalizationMetrics(result.beliefs, result.true_location, 4, 1e-6);
  }
  return report;
}

}  // namespace

class EvaluationPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void ShowsTheFiguresOfTheReportItRan() {
    const ExperimentReport report = SmallReport();
    EvaluationPanel panel;
    panel.resize(900, 600);
    std::atomic<int> runs{0};
    panel.SetRunner([&](const Progress& progress) {
      progress.Update(0.5, "evaluating");
      ++runs;
      return FiguresFromReport(report);
    });
    QSignalSpy finished(&panel, &EvaluationPanel::Finished);
    panel.Run();
    QVERIFY(finished.wait(10000));
    QVERIFY(finished.at(0).at(0).toBool());
    QCOMPARE(runs.load(), 1);
    QCOMPARE(panel.TableRowCount(), 3);
    for (int m = 0; m < 3; ++m) {
      const LocalizationMetrics& metrics = report.methods[m].metrics;
      QCOMPARE(panel.TableText(m, 0), QString(ViewMethodName(static_cast<ViewMethod>(m))));
      QCOMPARE(panel.TableText(m, 1), QString::number(metrics.recognition_rate, 'f', 1));
      QCOMPARE(panel.TableText(m, 2), QString::number(metrics.highest_score_rate, 'f', 1));
      QCOMPARE(panel.TableText(m, 3), QString::number(PaperTable::kRecognitionRate[m], 'f', 1));
      QCOMPARE(panel.TableText(m, 4), QString::number(PaperTable::kHighestScoreRate[m], 'f', 1));
    }
    // The report's own figures: actual always right; scaling highest at 4 of 8 inputs and
    // recognised at 7 of 8.
    QCOMPARE(panel.TableText(0, 2), QStringLiteral("100.0"));
    QCOMPARE(panel.TableText(2, 2), QStringLiteral("50.0"));
    QCOMPARE(panel.TableText(2, 1), QStringLiteral("87.5"));
    // Per location: scaling recognised 1 of 2 inputs at P3 and was never highest there.
    QCOMPARE(panel.LocationText(3, 0), QStringLiteral("P3"));
    QCOMPARE(panel.LocationText(3, 5), QStringLiteral("1/2"));
    QCOMPARE(panel.LocationText(3, 6), QStringLiteral("0/2"));
    QCOMPARE(panel.LocationText(0, 1), QStringLiteral("2/2"));
    // One heat map column per input and one row per location, brightest at the peak.
    for (int m = 0; m < 3; ++m) {
      const QImage heat = panel.BeliefHeatMap(m);
      QVERIFY(!heat.isNull());
      const int cw = heat.width() / 8, ch = heat.height() / 4;
      QCOMPARE(heat.width(), 8 * cw);
      QCOMPARE(heat.height(), 4 * ch);
      const QColor peak = heat.pixelColor(cw / 2, ch / 2);
      const QColor other = heat.pixelColor(cw / 2, ch + ch / 2);
      QVERIFY(peak.lightness() > other.lightness());
    }
  }

  void FailedAndCancelledRunsKeepThePreviousFigures() {
    EvaluationPanel panel;
    panel.SetFigures(FiguresFromReport(SmallReport()));
    const QString before = panel.TableText(2, 2);
    panel.SetRunner([](const Progress&) -> EvaluationFigures {
      throw InputError("route.json", 3, "vertices", "fewer than two locations");
    });
    QSignalSpy finished(&panel, &EvaluationPanel::Finished);
    panel.Run();
    QVERIFY(finished.wait(10000));
    QVERIFY(!finished.at(0).at(0).toBool());
    QVERIFY(finished.at(0).at(1).toString().contains("route.json"));
    QCOMPARE(panel.TableText(2, 2), before);

    std::atomic<bool> started{false};
    panel.SetRunner([&](const Progress& progress) -> EvaluationFigures {
      started = true;
      for (;;) {
        progress.Update(0.1, "waiting");
        QThread::msleep(5);
      }
    });
    panel.Run();
    while (!started) QTest::qWait(5);
    panel.Cancel();
    QVERIFY(finished.wait(10000));
    QVERIFY(!finished.at(1).at(0).toBool());
    QVERIFY(finished.at(1).at(1).toString().contains("cancelled"));
    QCOMPARE(panel.TableText(2, 2), before);
  }

  void ExportWritesTheReportFiles() {
    const ExperimentReport report = SmallReport();
    const auto folder = std::filesystem::temp_directory_path() /
                        ("viewseq_eval_export_" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder);
    WriteEvaluationReportFiles(report, folder);
    for (const char* name : {"report.json", "report.md", "table1.txt"}) {
      QVERIFY2(std::filesystem::exists(folder / name), name);
      QVERIFY2(std::filesystem::file_size(folder / name) > 0, name);
    }
    std::filesystem::remove_all(folder);
  }
};

}  // namespace viewseq::widgets

QTEST_MAIN(viewseq::widgets::EvaluationPanelTest)
#include "evaluation_panel_test.moc"
