// `viewseq study --out DIR [--quick] [--seeds N] [--bands LIST]`: how far from the driven road
// generated views work, with the oracle ladder (docs/modules/study.md).
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/cli/command.h"
#include "app/cli/command_demo_args.h"
#include "app/cli/settings_arguments.h"
#include "engine/core/error.h"
#include "engine/io/output_guard.h"
#include "engine/pipeline/study.h"

namespace viewseq::cli {
namespace {

// "0,3,6" -> {0, 3, 6}; throws UsageError naming --bands.
std::vector<double> ParseBands(const std::string& text) {
  std::vector<double> bands;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size()) {
      throw UsageError("--bands: '" + item + "' is not a distance in metres (e.g. --bands 0,3,10)");
    }
    bands.push_back(value);
  }
  if (bands.empty()) throw UsageError("--bands: give at least one distance (e.g. --bands 0,3,10)");
  return bands;
}

int RunStudyCommand(const Args& args) {
  const std::filesystem::path out = std::filesystem::absolute(args.Require("out"));
  RefuseReplacingForeignFolder({out, "--out"}, OutputFolderKind::kStudy, args.Has("force"));
  StudyOptions options = args.Has("quick") ? StudyOptions::Quick() : StudyOptions();
  options.seeds = static_cast<int>(args.GetInt("seeds", options.seeds));
  options.first_seed = static_cast<std::uint64_t>(
      args.GetInt("first-seed", static_cast<long long>(options.first_seed)));
  if (auto bands = args.Get("bands")) options.bands_m = ParseBands(*bands);
  options.include_test_route = !args.Has("no-test-route");
  PipelineSettings settings = SettingsFromArgs(args);
  settings.synthesis_method = ParseOptionValue(
      args, "method", SynthesisMethodName(settings.synthesis_method), SynthesisMethodFromName);
  options.experiment = ExperimentOptionsFor(settings);
  options.Check();  // an OptionsError is reported by main as the option typed ("--seeds 0")
  const Progress progress = MakeTerminalProgress();
  const StudyReport report = RunStudy(options, out, progress);
  FinishTerminalProgress();
  std::printf("%s", report.ToMarkdown().c_str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

const CommandRegistrar kStudy({
    "study",
    "measure how far from the acquisition road generated views localise: routes at lateral "
    "distances, five rungs from actual views to scaling, means over seeds with intervals",
    "",
    WithExperimentBuildOptions(WithLearningOptions(
        {{"out", "DIR", "output folder (report.json, report.md, curves, strips)", ""},
         {"force", "", "replace an existing --out that is not a study folder", ""},
         {"quick", "", "small images, few frames, two seeds (2-4 minutes)", ""},
         {"seeds", "N", "number of seeds (each a new world, acquisition, map and traversal)",
          "5 (quick: 2)"},
         {"first-seed", "N", "first seed", "1"},
         {"bands", "LIST", "lateral distances in metres, comma-separated, each in [0, 30]",
          "0,3,6,10,20,30"},
         {"method", "NAME", "how the generated views are made: ours or paper", "ours"},
         {"no-test-route", "", "leave out the campus test route", ""}})),
    RunStudyCommand,
});

}  // namespace
}  // namespace viewseq::cli
