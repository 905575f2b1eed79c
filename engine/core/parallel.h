#pragma once

#include <cstddef>
#include <functional>

namespace viewseq {

// Number of worker threads used by default: the hardware concurrency (at least 1), or the
// value of the environment variable VIEWSEQ_THREADS when set.
int DefaultThreadCount();

// Runs body(i) for i in [0, count) on up to `threads` threads (0 = DefaultThreadCount()),
// handing out indices dynamically. The first exception thrown by a body is rethrown here
// after all threads have stopped; remaining indices are skipped.
void ParallelFor(std::size_t count, const std::function<void(std::size_t)>& body, int threads = 0);

}  // namespace viewseq
