#pragma once

#include <vector>

namespace viewseq {

// The median of `values` (the upper one of the two middle values for an even count); 0 for
// an empty list.
double Median(std::vector<double> values);

}  // namespace viewseq
