// `viewseq export --project P.vsproj --route NAME [--method proposed] --out X.vsroute`: a
// trained route package from a project, training what is not trained yet.
#include <cstdio>
#include <filesystem>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/pipeline/project_export.h"

namespace viewseq::cli {
namespace {

namespace fs = std::filesystem;

int RunExport(const Args& args) {
  ProjectExportOptions options;
  options.project_file = fs::absolute(args.Require("project"));
  options.route_name = args.Require("route");
  try {
    options.method = ViewMethodFromName(args.GetOr("method", "proposed"));
  } catch (const OptionsError& e) {
    throw UsageError(std::string("--method: ") + e.what());
  }
  options.out = fs::absolute(args.Require("out"));
  options.force = args.Has("force");
  options.signing_key = args.GetOr("sign", "");
  options.generator = std::string("viewseq ") + VIEWSEQ_VERSION;
  const ProjectExportResult result = ExportProjectRoute(options, MakeTerminalProgress());
  FinishTerminalProgress();
  std::printf("wrote %s (%.1f KiB, %zu locations, %s views)\n", result.out.string().c_str(),
              static_cast<double>(result.bytes) / 1024.0, result.locations,
              ViewMethodName(options.method));
  return 0;
}

const CommandRegistrar kExport({
    "export",
    "write a trained route package (.vsroute) of a project's route, training what is missing",
    "",
    {{"project", "P.vsproj", "the project", ""},
     {"route", "NAME", "route of the project", ""},
     {"method", "NAME", "views to package: actual, proposed or scaling", "proposed"},
     {"out", "X.vsroute", "package to write", ""},
     {"force", "", "replace an existing package", ""},
     {"sign", "KEY", "sign the package with this private key (viewseq package keygen)", ""}},
    RunExport,
});

}  // namespace
}  // namespace viewseq::cli
