#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/progress.h"
#include "engine/package/route_package.h"
#include "engine/pipeline/experiment.h"

namespace viewseq {

// The experiment settings a project was made with: ExperimentOptionsFor its pipeline settings
// (PipelineSettingsFromProject). Throws InputError naming `source` and the field.
ExperimentOptions ExperimentOptionsFromSettings(const nlohmann::json& settings,
                                                const std::string& source);

// Parses "actual", "proposed" or "scaling". Throws OptionsError naming the others.
ViewMethod ViewMethodFromName(const std::string& name);

struct ProjectExportOptions {
  std::filesystem::path project_file;  // the .vsproj
  std::string route_name;              // a route of the project with generated views
  ViewMethod method = ViewMethod::kProposed;
  std::filesystem::path out;  // the .vsroute to write
  bool force = false;         // replace an existing package
  std::string generator = "viewseq";
  // A private Ed25519 key (viewseq package keygen) to sign the package with; empty: unsigned.
  std::filesystem::path signing_key;
};

struct ProjectExportResult {
  std::filesystem::path out;
  std::uint64_t bytes = 0;
  std::size_t locations = 0;
  bool trained_now = false;  // false when the project's trained models were reused
};

// Writes the trained route package of one route of a project (the studio's File > Export
// route package and `viewseq export`). Reuses the models trained next to the route's views
// (models/objects.svm, models/<method>/) when they exist, with the figures of report.json;
// otherwise trains and evaluates them from the project's folders (EvaluateRoute). The package
// is written atomically; nothing is left behind on failure. Throws IoError when `out` exists
// and `force` is off, InputError naming the project file for an unknown route or a route
// without views, CancelledError.
ProjectExportResult ExportProjectRoute(const ProjectExportOptions& options,
                                       const Progress& progress = {});

}  // namespace viewseq
