#pragma once

#include <cstdint>
#include <fstream>

#include <sys/resource.h>
#include <unistd.h>

namespace viewseq::test {

// Caps this process's address space at what it uses now plus `budget_bytes` for the lifetime
// of the object, so that a reader that lets a number in a file decide how much it allocates
// fails (std::bad_alloc) instead of passing on a machine with memory to spare. Restores the
// previous soft limit afterwards. Use in single-threaded tests only. Under AddressSanitizer
// (the asan preset), whose shadow memory needs terabytes of address space, it does nothing.
#if defined(__SANITIZE_ADDRESS__)
#define VIEWSEQ_MEMORY_CAP_DISABLED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VIEWSEQ_MEMORY_CAP_DISABLED 1
#endif
#endif
class MemoryCap {
 public:
  explicit MemoryCap(std::uint64_t budget_bytes) {
    getrlimit(RLIMIT_AS, &previous_);
#ifdef VIEWSEQ_MEMORY_CAP_DISABLED
    (void)budget_bytes;
    return;
#endif
    std::uint64_t pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const std::uint64_t used = pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
    rlimit cap = previous_;
    cap.rlim_cur = used + budget_bytes;
    if (previous_.rlim_max != RLIM_INFINITY && cap.rlim_cur > previous_.rlim_max) {
      cap.rlim_cur = previous_.rlim_max;
    }
    setrlimit(RLIMIT_AS, &cap);
  }
  ~MemoryCap() { setrlimit(RLIMIT_AS, &previous_); }
  MemoryCap(const MemoryCap&) = delete;
  MemoryCap& operator=(const MemoryCap&) = delete;

 private:
  rlimit previous_{};
};

}  // namespace viewseq::test
