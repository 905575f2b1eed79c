// viewseq: the command line of ViewSeq Studio. Thin: parses arguments, installs the log sink,
// runs one registered command and maps errors to exit codes (0 ok, 1 failure, 2 bad usage).
#include <cstdio>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/core/log.h"

namespace viewseq::cli {
namespace {

void PrintOverview() {
  std::cout << "viewseq " << VIEWSEQ_VERSION
            << ": view sequence generation for view-based navigation\n\n"
               "usage: viewseq COMMAND [options]   (viewseq COMMAND --help for its options)\n\n"
               "commands:\n";
  for (const Command& command : Commands()) {
    std::printf("  %-18s %s\n", command.name.c_str(), command.summary.c_str());
  }
}

void PrintHelp(const Command& command) {
  std::cout << "usage: viewseq " << command.name << (command.usage.empty() ? "" : " ")
            << command.usage << " [options]\n\n"
            << command.summary << "\n";
  if (!command.options.empty()) std::cout << "\noptions:\n";
  for (const OptionSpec& option : command.options) {
    std::string left = "--" + option.name + (option.value.empty() ? "" : " " + option.value);
    std::printf("  %-26s %s", left.c_str(), option.help.c_str());
    if (!option.default_value.empty()) std::printf(" (default: %s)", option.default_value.c_str());
    std::printf("\n");
  }
}

// Finds the longest registered command name matching the first words of argv.
const Command* FindCommand(const std::vector<std::string>& words, std::size_t* consumed) {
  const Command* best = nullptr;
  std::size_t best_words = 0;
  for (const Command& command : Commands()) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (start <= command.name.size()) {
      std::size_t end = command.name.find(' ', start);
      if (end == std::string::npos) end = command.name.size();
      parts.push_back(command.name.substr(start, end - start));
      start = end + 1;
    }
    if (parts.size() > words.size() || parts.size() <= best_words) continue;
    bool match = true;
    for (std::size_t i = 0; i < parts.size(); ++i) match &= parts[i] == words[i];
    if (match) {
      best = &command;
      best_words = parts.size();
    }
  }
  *consumed = best_words;
  return best;
}

int Run(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc);
  if (words.empty() || words[0] == "--help" || words[0] == "-h" || words[0] == "help") {
    PrintOverview();
    return words.empty() ? 2 : 0;
  }
  if (words[0] == "--version") {
    std::cout << "viewseq " << VIEWSEQ_VERSION << "\n";
    return 0;
  }
  std::size_t consumed = 0;
  const Command* command = FindCommand(words, &consumed);
  if (!command) {
    // `viewseq route` alone: name the commands it starts.
    std::string nested;
    for (const Command& c : Commands()) {
      if (c.name.rfind(words[0] + " ", 0) == 0) nested += (nested.empty() ? "" : ", ") + c.name;
    }
    if (!nested.empty()) {
      std::cerr << "viewseq: '" << words[0] << "' needs a subcommand: " << nested
                << " (see viewseq --help)\n";
    } else {
      std::cerr << "viewseq: unknown command '" << words[0] << "' (see viewseq --help)\n";
    }
    return 2;
  }
  std::vector<std::string> rest(words.begin() + consumed, words.end());
  for (const auto& word : rest) {
    if (word == "--help" || word == "-h") {
      PrintHelp(*command);
      return 0;
    }
  }
  SetLogSink([](LogLevel level, const std::string& message) {
    if (level == LogLevel::kDebug && !std::getenv("VIEWSEQ_DEBUG")) return;
    FinishTerminalProgress();
    std::cerr << "viewseq: " << LogLevelName(level) << ": " << message << "\n";
  });
  Args args;
  try {
    args = ParseArgs(command->options, rest);
    const int code = command->run(args);
    FinishTerminalProgress();
    return code;
  } catch (const OptionsError& e) {
    // An option value out of its range is wrong use of the command line: exit 2, named as
    // the user typed it.
    FinishTerminalProgress();
    std::cerr << "viewseq " << command->name << ": "
              << UsageMessageForOptionsError(*command, args, e.what()) << "\n";
    return 2;
  } catch (const UsageError& e) {
    FinishTerminalProgress();
    std::cerr << "viewseq " << command->name << ": " << e.what() << "\n";
    return 2;
  } catch (const InputError& e) {
    // Bad input (a malformed file, an unknown name, an output that is an input): exit 1, like
    // every other failure; 2 is kept for wrong use of the command line.
    FinishTerminalProgress();
    std::cerr << "viewseq " << command->name << ": error: " << e.what() << "\n";
    return 1;
  } catch (const CancelledError&) {
    FinishTerminalProgress();
    std::cerr << "viewseq " << command->name << ": cancelled; nothing was written\n";
    return 1;
  } catch (const std::bad_alloc&) {
    FinishTerminalProgress();
    std::cerr << "viewseq " << command->name
              << ": error: out of memory (an input declares more data than fits; see the "
                 "inputs given)\n";
    return 1;
  } catch (const std::exception& e) {
    FinishTerminalProgress();
    std::cerr << "viewseq " << command->name << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace
}  // namespace viewseq::cli

int main(int argc, char** argv) { return viewseq::cli::Run(argc, argv); }
