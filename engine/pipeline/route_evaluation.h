#pragma once

#include <filesystem>

#include "engine/core/progress.h"
#include "engine/pipeline/experiment.h"

namespace viewseq {

// Writes the report files of `viewseq evaluate` into `folder`: report.json (every figure,
// ExperimentReport::ToJson), report.md (ToMarkdown) and table1.txt (TableText). Each file is
// written atomically; the folder is created. Throws IoError.
void WriteEvaluationReportFiles(const ExperimentReport& report,
                                const std::filesystem::path& folder);

// The settings of the studio's Evaluate job.
struct RouteEvaluationSettings {
  EvaluateRouteOptions evaluate;
  // Where a finished run leaves its trained models (models/objects.svm, models/<method>/),
  // which the route package export reuses, and its report files; empty: nothing is written.
  std::filesystem::path keep_dir;
};

// Evaluates a route's view folders (EvaluateRoute) and, with `keep_dir`, leaves the trained
// models there, staged as one models/ folder that replaces the previous one only when all are
// written, then the report files (WriteEvaluationReportFiles). A failed or cancelled run
// leaves `keep_dir` as it was. Throws what EvaluateRoute throws, ComputationError for an
// incomplete report, IoError.
ExperimentReport EvaluateRouteAndKeep(const RouteEvaluationSettings& settings,
                                      const Progress& progress);

}  // namespace viewseq
