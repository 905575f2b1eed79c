#include "engine/recognition/libsvm_model_text.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/core/error.h"

namespace viewseq {

LibsvmModelInfo InspectLibsvmModel(std::string_view text, const std::string& source) {
  LibsvmModelInfo info;
  std::istringstream in{std::string(text)};
  std::string line;
  int line_number = 0;
  bool in_vectors = false;
  int vectors = 0;
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw InputError(source, line_number, field, problem);
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    if (!in_vectors) {
      std::string key;
      if (!(words >> key)) continue;
      if (key == "SV") {
        in_vectors = true;
        continue;
      }
      if (key == "svm_type") {
        words >> info.svm_type;
      } else if (key == "kernel_type") {
        words >> info.kernel_type;
      } else if (key == "nr_class") {
        if (!(words >> info.nr_class) || info.nr_class < 1) fail(key, "must be a positive count");
      } else if (key == "total_sv") {
        if (!(words >> info.total_sv) || info.total_sv < 0) fail(key, "must be a count");
      } else if (key == "label") {
        int label = 0;
        while (words >> label) info.labels.push_back(label);
      } else if (key == "degree" || key == "gamma" || key == "coef0" || key == "rho" ||
                 key == "probA" || key == "probB" || key == "nr_sv") {
        double value = 0;
        while (words >> value) {
          if (!std::isfinite(value)) fail(key, "must hold finite numbers");
        }
        if (!words.eof()) fail(key, "must hold numbers");
      } else {
        fail(key, "unknown libsvm model header field");
      }
      continue;
    }
    if (line.empty()) continue;
    ++vectors;
    const int coefficients = std::max(1, info.nr_class - 1);
    for (int c = 0; c < coefficients; ++c) {
      double coefficient = 0;
      if (!(words >> coefficient) || !std::isfinite(coefficient)) {
        fail("SV", "support vector " + std::to_string(vectors) + " lacks its coefficients");
      }
    }
    std::string pair;
    int previous = 0;
    while (words >> pair) {
      const auto colon = pair.find(':');
      if (colon == std::string::npos) fail("SV", "'" + pair + "' is not index:value");
      char* end = nullptr;
      const long index = std::strtol(pair.c_str(), &end, 10);
      if (end != pair.c_str() + colon || index <= previous) {
        fail("SV", "feature indices must be positive and increasing ('" + pair + "')");
      }
      const double value = std::strtod(pair.c_str() + colon + 1, &end);
      if (end != pair.c_str() + pair.size() || !std::isfinite(value)) {
        fail("SV", "'" + pair + "' has no finite value");
      }
      previous = static_cast<int>(index);
      info.max_feature_index = std::max(info.max_feature_index, previous);
    }
  }
  if (info.svm_type.empty()) fail("svm_type", "is missing (not a libsvm model)");
  if (info.kernel_type.empty()) fail("kernel_type", "is missing");
  if (!in_vectors) fail("SV", "the support vector section is missing");
  const bool classifier = info.svm_type == "c_svc" || info.svm_type == "nu_svc";
  if (classifier && static_cast<int>(info.labels.size()) != info.nr_class) {
    fail("label", "must list nr_class labels");
  }
  if (vectors != info.total_sv) {
    fail("total_sv", "says " + std::to_string(info.total_sv) + " support vectors but " +
                         std::to_string(vectors) + " are present (truncated model?)");
  }
  return info;
}

}  // namespace viewseq
