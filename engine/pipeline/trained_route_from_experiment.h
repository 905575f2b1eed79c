#pragma once

#include <string>

#include "engine/package/package_export.h"
#include "engine/pipeline/experiment.h"

namespace viewseq {

// The trained parts of `method` from a complete experiment report, with its figures (Table I
// column, recognition accuracy) as the evaluation. `source_map_id` is read from the report's
// map folder when empty. Throws InputError when the report is incomplete or lacks the method.
TrainedRoute TrainedRouteFromExperiment(const ExperimentReport& report, ViewMethod method,
                                        std::string source_map_id = "");

}  // namespace viewseq
