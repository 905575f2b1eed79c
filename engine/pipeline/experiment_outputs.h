#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

#include "engine/pipeline/experiment.h"

namespace viewseq {

// Draws the window labels of a view as coloured markers (tree green, building pink, uniform
// blue, other yellow; sky unmarked), as in the paper's Fig. 8.
cv::Mat DrawWindowLabels(const cv::Mat& image, const WindowGrid& grid,
                         const std::vector<WindowRecognition>& windows);

// The paper's Fig. 8 for the report's three picture locations: one row per location, columns
// actual, proposed, scaling, each view above its recognised labels.
cv::Mat DrawViewComparison(const ExperimentReport& report);

// Belief over time of one method: inputs left to right, locations top to bottom (darker =
// higher belief), the true location outlined in red.
cv::Mat DrawBeliefImage(const ExperimentReport& report, ViewMethod method);

// Writes everything a person and `viewseq evaluate` need into `dir` (docs/formats.md,
// "Experiment report"): models/objects.svm(.json), models/<method>/ location models,
// views/<method>/<location id>/NN.png, test/<location id>/NN.png, views_abc.png,
// belief_<method>.png, report.md and, last, report.json. Throws IoError.
void WriteExperimentOutputs(const ExperimentReport& report, const std::filesystem::path& dir);

}  // namespace viewseq
