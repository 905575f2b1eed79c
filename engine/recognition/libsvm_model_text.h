#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace viewseq {

// What the header of a libsvm text model says, enough to check it before libsvm reads it
// and against a package's manifest.
struct LibsvmModelInfo {
  std::string svm_type;
  std::string kernel_type;
  int nr_class = 0;
  int total_sv = 0;
  std::vector<int> labels;
  int max_feature_index = 0;  // largest index used by any support vector (1-based)
};

// Parses a libsvm text model (header and support vectors). Throws InputError naming `source`,
// the line and the field when it is malformed. libsvm's own reader trusts its input (a
// truncated model crashes it), so every model is checked here first.
LibsvmModelInfo InspectLibsvmModel(std::string_view text, const std::string& source);

}  // namespace viewseq
