#pragma once

#include <cmath>
#include <string>

#include "engine/core/error.h"

namespace viewseq {

// Helpers for the Options pattern: every algorithm has an `Options` struct with commented
// defaults and `void Check() const`, which throws OptionsError naming the bad field.
//
//   void Check() const {
//     CheckOption(window_px > 0, "window_px", "must be positive");
//   }
inline void CheckOption(bool ok, const std::string& field, const std::string& requirement) {
  if (!ok) throw OptionsError("option '" + field + "' " + requirement);
}

inline void CheckFinite(double value, const std::string& field) {
  CheckOption(std::isfinite(value), field, "must be a finite number");
}

}  // namespace viewseq
