#pragma once

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/progress.h"

namespace viewseq::cli {

// Wrong use of the command line (unknown option, missing value): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One option a command accepts. Flags take no value.
struct OptionSpec {
  std::string name;   // without the leading "--"
  std::string value;  // placeholder shown in help ("PATH"); empty for a flag
  std::string help;
  std::string default_value;  // shown in help; empty = none
};

// Parsed arguments of one command.
class Args {
 public:
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> Get(const std::string& name) const;
  // The value of a required option; throws UsageError naming it when absent.
  std::string Require(const std::string& name) const;
  std::string GetOr(const std::string& name, const std::string& fallback) const;
  // Numeric values; throw UsageError when the value is not a finite number / integer.
  double GetDouble(const std::string& name, double fallback) const;
  long long GetInt(const std::string& name, long long fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  friend Args ParseArgs(const std::vector<OptionSpec>&, const std::vector<std::string>&);
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

// The option of `command` that sets the Options field `field` ("max_frames" -> "frames",
// "spacing_m" -> "spacing", "camera_height_m" -> "camera-height"), or "" when none does.
struct Command;
std::string OptionForField(const Command& command, const std::string& field);

// Rewrites an OptionsError message ("option 'max_frames' must not be negative") in the
// terms of the command line ("--frames -1: must not be negative"); unchanged when the field
// is not one of the command's options.
std::string UsageMessageForOptionsError(const Command& command, const Args& args,
                                        const std::string& message);

// The message of a refused option value, as the user typed it: "--camera foo: model must be
// 'pinhole' or 'equirect'" (the value's own quotation in `problem` is not repeated).
std::string OptionValueMessage(const std::string& option, const std::string& value,
                               const std::string& problem);

// `parse` applied to the value of option `name` (or to `fallback` when it is absent). Values
// that name something (a camera, a condition) are checked by engine parsers that throw
// InputError without a file; that is wrong use of the command line, so it becomes a UsageError
// (exit 2) naming the option as typed. An InputError naming a file (`--world scene.json`) stays
// bad input (exit 1).
template <typename Parse>
auto ParseOptionValue(const Args& args, const std::string& name, const std::string& fallback,
                      Parse&& parse) -> decltype(parse(fallback)) {
  const std::string value = args.GetOr(name, fallback);
  try {
    return parse(value);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw UsageError(OptionValueMessage(name, value, e.what()));
  }
}

// Parses `--name value`, `--name=value` and flags; rejects unknown options.
Args ParseArgs(const std::vector<OptionSpec>& options, const std::vector<std::string>& argv);

struct Command {
  std::string name;     // may contain a space for nested commands ("world export")
  std::string summary;  // one line for `viewseq --help`
  std::string usage;    // positional part of the usage line, e.g. "PATH"
  std::vector<OptionSpec> options;
  // Runs the command; returns the exit code (0 success, 1 failure). Engine errors thrown
  // from here are reported by main with exit code 1, UsageError with 2.
  std::function<int(const Args&)> run;
};

// Registration happens from static objects in each command's file.
void RegisterCommand(Command command);
const std::vector<Command>& Commands();

struct CommandRegistrar {
  explicit CommandRegistrar(Command command) { RegisterCommand(std::move(command)); }
};

// A Progress that prints a single updating line on stderr and is cancelled by Ctrl-C.
Progress MakeTerminalProgress();
// Ends the progress line (prints a newline if one is pending).
void FinishTerminalProgress();

}  // namespace viewseq::cli
