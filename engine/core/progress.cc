#include "engine/core/progress.h"

#include <algorithm>

#include "engine/core/error.h"

namespace viewseq {

void CancellationToken::ThrowIfCancelled() const {
  if (IsCancelled()) throw CancelledError();
}

void Progress::Update(double fraction, const std::string& stage) const {
  token_.ThrowIfCancelled();
  if (callback_) callback_(std::clamp(fraction, 0.0, 1.0), stage);
}

Progress Progress::Sub(double begin, double end) const {
  if (!callback_) return Progress(nullptr, token_);
  ProgressCallback parent = callback_;
  return Progress(
      [parent, begin, end](double fraction, const std::string& stage) {
        parent(begin + (end - begin) * std::clamp(fraction, 0.0, 1.0), stage);
      },
      token_);
}

}  // namespace viewseq
