// `viewseq demo --out DIR [--quick]`: the paper's experiment from nothing, Table I printed.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli/command.h"
#include "app/cli/command_demo_args.h"
#include "app/cli/settings_arguments.h"
#include "engine/core/error.h"
#include "engine/io/output_guard.h"
#include "engine/io/project_file.h"
#include "engine/package/package_export.h"
#include "engine/package/route_package.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/experiment_outputs.h"
#include "engine/pipeline/trained_route_from_experiment.h"
#include "engine/route/route.h"

namespace viewseq::cli {
namespace {

// The tree of the run: --settings, then the flags; `--method` names are checked here (a
// misspelt one is wrong use, exit 2).
PipelineSettings SettingsOfDemo(const Args& args) {
  PipelineSettings settings = SettingsFromArgs(args);
  settings.synthesis_method = ParseOptionValue(
      args, "method", SynthesisMethodName(settings.synthesis_method), SynthesisMethodFromName);
  return settings;
}

int RunDemo(const Args& args) {
  const std::filesystem::path out = std::filesystem::absolute(args.Require("out"));
  // The demo replaces DIR/dataset, DIR/map, DIR/views and the reports: only in a folder it
  // wrote before, an empty one, or with --force.
  RefuseReplacingForeignFolder({out, "--out"}, OutputFolderKind::kDemo, args.Has("force"));
  const PipelineSettings settings = SettingsOfDemo(args);
  const ExperimentOptions options = ExperimentOptionsFor(settings);
  options.Check();
  const Progress progress = MakeTerminalProgress();
  const ExperimentReport report = RunExperiment(options, out, progress);
  FinishTerminalProgress();
  WriteExperimentOutputs(report, out);

  Project project;
  project.file = out / "campus.vsproj";
  project.name = "campus";
  project.world = "campus";
  project.dataset_dir = report.dataset_dir;
  project.map_dir = report.map_dir;
  project.routes.push_back(RouteToJson(report.route));
  project.views_dirs[report.route.name] = out / "views";
  project.settings["pipeline"] = PipelineSettingsToJson(settings);
  WriteProject(project);
  // The test route as a trained package, so that one command gives a newcomer a package.
  TrainedRoute trained = TrainedRouteFromExperiment(report, ViewMethod::kProposed);
  trained.generator = std::string("viewseq ") + VIEWSEQ_VERSION;
  WriteRoutePackageOptions replace;
  replace.force = true;  // the demo rewrites everything in DIR
  const std::uint64_t package_size =
      WriteRoutePackage(BuildRoutePackageContents(trained), out / "test.vsroute", replace);

  std::printf("%s", report.TableText().c_str());
  const auto& r = report.recognition;
  std::printf("object recognition on %s: %.1f %% of %d windows\n",
              options.recognizer_test_condition.c_str(), 100 * r.accuracy, r.total);
  std::printf("route package: %s (%.1f KiB)\n", (out / "test.vsroute").string().c_str(),
              static_cast<double>(package_size) / 1024.0);
  std::printf("total %.1f s; report: %s\n", report.total_seconds,
              (out / "report.md").string().c_str());
  return 0;
}

const CommandRegistrar kDemo({
    "demo",
    "run the paper's experiment from nothing (simulate, map, generate views, train, localise) "
    "and print Table I",
    "",
    WithExperimentBuildOptions(WithLearningOptions(
        {{"out", "DIR", "output folder (dataset, map, views, models, report, pictures)", ""},
         {"force", "", "replace an existing --out that is not a demo folder", ""},
         {"quick", "", "small images and few frames (about a minute)", ""},
         {"seed", "N", "seed of the world, the noise and the SVMs", "1"},
         {"method", "NAME", "how the proposed views are made: ours or paper (the paper's rules)",
          "ours"},
         {"window-px", "PX", "object-recognition window size", "20 (quick: 10)"},
         {"encoding", "NAME", "location-SVM input: onehot or probabilities", "onehot"},
         {"inputs-per-location", "N", "test inputs around each location", "5"},
         {"sensitivity", "", "also measure window size, feature set and encoding", ""}})),
    RunDemo,
});

}  // namespace
}  // namespace viewseq::cli
