#pragma once

#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace viewseq {

// Base of every exception the engine throws. Callers at job boundaries catch this type and
// report `what()`; the engine never aborts and never prints.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Input that cannot be used: a malformed file, an unknown name, a non-finite number. The
// message names the file, the line (0 when not line based) and the field.
class InputError : public Error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& problem);
  // For input that is not a file (a command-line value, a camera string).
  explicit InputError(const std::string& problem);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string field_;
};

// An Options struct whose Check() failed; names the field and the allowed range.
class OptionsError : public Error {
 public:
  using Error::Error;
};

// Reading or writing a file failed at the operating-system level.
class IoError : public Error {
 public:
  using Error::Error;
};

// A long job stopped because its CancellationToken was set. Not a failure: jobs that catch
// it leave their outputs as they were.
class CancelledError : public Error {
 public:
  CancelledError() : Error("cancelled") {}
};

// An algorithm could not produce a result from valid input (too few points, no baseline).
class ComputationError : public Error {
 public:
  using Error::Error;
};

// Runs `read` (a reader of `file`) and turns std::bad_alloc into an InputError naming the
// file: whatever bounds a reader checks, an input is what made it ask for the memory.
template <typename Read>
auto NameInputOnBadAlloc(const std::string& file, Read&& read) -> decltype(read()) {
  try {
    return std::forward<Read>(read)();
  } catch (const std::bad_alloc&) {
    throw InputError(file, 0, "",
                     "not enough memory to read it (it declares more data than fits in memory)");
  }
}

}  // namespace viewseq
