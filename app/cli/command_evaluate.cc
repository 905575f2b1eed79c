// `viewseq evaluate`: the experiment's learning and evaluation on existing folders.
#include <cstdio>
#include <filesystem>

#include "app/cli/command.h"
#include "app/cli/command_demo_args.h"
#include "app/cli/settings_arguments.h"
#include "engine/core/error.h"
#include "engine/io/output_guard.h"
#include "engine/pipeline/experiment.h"
#include "engine/pipeline/experiment_outputs.h"

namespace viewseq::cli {
namespace {

int RunEvaluate(const Args& args) {
  EvaluateRouteOptions o;
  o.route_file = args.Require("route");
  o.views_dir = args.Require("views");
  o.test_dir = args.Require("test");
  o.dataset_dir = args.GetOr("dataset", "");
  o.map_dir = args.GetOr("map", "");
  o.recognizer_model = args.GetOr("recognizer", "");
  o.window_labels = args.GetOr("window-labels", "");
  o.experiment = ExperimentOptionsFor(SettingsFromArgs(args));
  const std::filesystem::path out = args.Require("out");
  // What the outputs would overwrite: none of it may be an input.
  const std::vector<NamedPath> inputs = {{o.route_file, "--route"},
                                         {o.views_dir, "--views"},
                                         {o.test_dir, "--test"},
                                         {o.recognizer_model, "--recognizer"},
                                         {o.window_labels, "--window-labels"},
                                         {o.dataset_dir, "--dataset"},
                                         {o.map_dir, "--map"}};
  for (const char* written :
       {"views", "test", "models", "report.md", "report.json", "views_abc.png"}) {
    RefuseOutputOverInputs({out / written, "--out"}, inputs);
  }
  const Progress progress = MakeTerminalProgress();
  const ExperimentReport report = EvaluateRoute(o, progress);
  FinishTerminalProgress();
  WriteExperimentOutputs(report, out);
  std::printf("%s", report.TableText().c_str());
  std::printf("report: %s\n", (out / "report.md").string().c_str());
  return 0;
}

const CommandRegistrar kEvaluate({
    "evaluate",
    "train location SVMs from existing view folders and localise test inputs (Table I)",
    "",
    {{"route", "FILE", "route JSON whose locations the views belong to", ""},
     {"views", "DIR", "views/<actual|proposed|scaling>/<location id>/NN.png", ""},
     {"test", "DIR", "test inputs <location id>/NN.png in route order", ""},
     {"out", "DIR", "where report.json, report.md, models and pictures go", ""},
     {"recognizer", "FILE", "object model (objects.svm with objects.svm.json)", ""},
     {"window-labels", "FILE", "window-label file of real images to train the object model", ""},
     {"dataset", "DIR", "acquisition dataset (recorded in the report)", ""},
     {"map", "DIR", "map folder (recorded in the report)", ""},
     {"window-px", "PX", "window size when training an object model", "20"},
     {"hfov", "DEG", "horizontal field of view of the views", "80"},
     {"encoding", "NAME", "location-SVM input: onehot or probabilities", "onehot"},
     {"quick", "", "the quick preset's learning settings", ""},
     {"sensitivity", "", "also measure window size, feature set and encoding", ""},
     {"likelihood", "NAME", "location-SVM output as likelihood: probability or decision",
      "probability"},
     {"p-stay", "P", "Markov motion model: probability of staying", "0.6"},
     {"p-advance", "P", "Markov motion model: probability of moving to the next location", "0.38"},
     {"epsilon", "E", "belief above which a location counts as non-zero", "0.001"}},
    RunEvaluate,
});

}  // namespace
}  // namespace viewseq::cli
