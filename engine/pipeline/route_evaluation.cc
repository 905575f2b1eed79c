#include "engine/pipeline/route_evaluation.h"

#include <system_error>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace viewseq {

void WriteEvaluationReportFiles(const ExperimentReport& report,
                                const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw IoError("cannot create folder " + folder.string() + ": " + error.message());
  WriteFileAtomically(folder / "report.json", report.ToJson().dump(2) + "\n");
  WriteFileAtomically(folder / "report.md", report.ToMarkdown());
  WriteFileAtomically(folder / "table1.txt", report.TableText());
}

ExperimentReport EvaluateRouteAndKeep(const RouteEvaluationSettings& settings,
                                      const Progress& progress) {
  ExperimentReport report = EvaluateRoute(settings.evaluate, progress);
  if (!report.complete) throw ComputationError(report.error);
  if (settings.keep_dir.empty()) return report;
  progress.Update(1.0, "saving the models");
  AtomicDirectory models(settings.keep_dir / "models");
  if (report.recognizer) report.recognizer->Save(models.staging() / "objects.svm");
  for (const MethodResult& result : report.methods) {
    if (result.models) result.models->Save(models.staging() / ViewMethodName(result.method));
  }
  progress.ThrowIfCancelled();
  models.Commit();
  WriteEvaluationReportFiles(report, settings.keep_dir);
  return report;
}

}  // namespace viewseq
