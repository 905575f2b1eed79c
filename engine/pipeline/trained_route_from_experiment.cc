#include "engine/pipeline/trained_route_from_experiment.h"

#include "engine/core/error.h"
#include "engine/mapping/map_io.h"
#include "engine/pipeline/pipeline_settings.h"

namespace viewseq {

TrainedRoute TrainedRouteFromExperiment(const ExperimentReport& report, ViewMethod method,
                                        std::string source_map_id) {
  const std::string name = ViewMethodName(method);
  if (!report.complete) {
    throw InputError("the experiment did not complete: " + report.error);
  }
  const MethodResult& result = report.Method(method);
  if (!result.models) throw InputError("the experiment has no trained models for " + name);
  TrainedRoute t;
  t.route = report.route;
  t.locations = report.locations;
  t.camera = report.camera;
  t.recognizer = report.recognizer;
  t.models = result.models;
  t.filter = report.options.filter;
  t.views = result.views;
  t.view_method = name;
  t.placement_spacing_m = report.options.placement.spacing_m;
  t.settings = PipelineSettingsToJson(SettingsOfExperiment(report.options));
  if (source_map_id.empty() && !report.map_dir.empty()) {
    source_map_id = LoadMap(report.map_dir).id;
  }
  t.source_map_id = source_map_id;
  t.evaluation = {{"source", "experiment"},
                  {"test_condition", report.options.test_condition},
                  {"inputs", result.metrics.inputs},
                  {"recognition_rate", result.metrics.recognition_rate},
                  {"highest_score_rate", result.metrics.highest_score_rate},
                  {"single_view_accuracy", result.single_view_accuracy},
                  {"object_accuracy", report.recognition.accuracy}};
  return t;
}

}  // namespace viewseq
