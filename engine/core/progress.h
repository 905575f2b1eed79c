#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace viewseq {

// Shared stop flag of a long job. Copies share the flag: the GUI or a signal handler keeps one
// and calls Cancel(), the job checks it in its loops. Thread-safe.
class CancellationToken {
 public:
  CancellationToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void Cancel() const { flag_->store(true); }
  bool IsCancelled() const { return flag_->load(); }
  // Throws CancelledError when cancelled.
  void ThrowIfCancelled() const;

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

// Called with the fraction done (0..1) of the current stage and the stage's name. May be
// called from worker threads; receivers must be thread-safe.
using ProgressCallback = std::function<void(double fraction, const std::string& stage)>;

// What a long engine job receives: where to report progress and when to stop. A default
// Progress reports nowhere and is never cancelled.
class Progress {
 public:
  Progress() = default;
  Progress(ProgressCallback callback, CancellationToken token)
      : callback_(std::move(callback)), token_(std::move(token)) {}

  // Reports progress of `stage`; also throws CancelledError when cancelled, so that every
  // report is a cancellation point.
  void Update(double fraction, const std::string& stage) const;
  void ThrowIfCancelled() const { token_.ThrowIfCancelled(); }
  bool IsCancelled() const { return token_.IsCancelled(); }
  const CancellationToken& token() const { return token_; }

  // A Progress for a sub-stage covering [begin, end] of this one's range.
  Progress Sub(double begin, double end) const;

 private:
  ProgressCallback callback_;
  CancellationToken token_;
};

}  // namespace viewseq
