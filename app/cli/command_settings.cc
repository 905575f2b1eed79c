// `viewseq settings show [--settings FILE] [flags]`: the effective pipeline settings tree.
#include <iostream>

#include "app/cli/command.h"
#include "app/cli/settings_arguments.h"
#include "engine/pipeline/pipeline_settings.h"

namespace viewseq::cli {
namespace {

int RunSettingsShow(const Args& args) {
  if (!args.positional().empty()) throw UsageError("settings show takes no positional arguments");
  PipelineSettings settings = SettingsFromArgs(args);
  settings.synthesis_method = ParseOptionValue(
      args, "method", SynthesisMethodName(settings.synthesis_method), SynthesisMethodFromName);
  std::cout << PipelineSettingsToJson(settings).dump(2) << "\n";
  return 0;
}

const CommandRegistrar kSettingsShow({
    "settings show",
    "print the effective pipeline settings tree as JSON (--settings and the flags applied)",
    "",
    WithAllSettingsOptions({}),
    RunSettingsShow,
});

}  // namespace
}  // namespace viewseq::cli
