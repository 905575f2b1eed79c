#include "app/cli/command.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <mutex>

#include <unistd.h>

#include "app/cli/settings_arguments.h"

namespace viewseq::cli {

std::optional<std::string> Args::Get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::Require(const std::string& name) const {
  auto value = Get(name);
  if (!value) throw UsageError("missing required option --" + name);
  return *value;
}

std::string Args::GetOr(const std::string& name, const std::string& fallback) const {
  return Get(name).value_or(fallback);
}

double Args::GetDouble(const std::string& name, double fallback) const {
  auto value = Get(name);
  if (!value) return fallback;
  char* end = nullptr;
  const double number = std::strtod(value->c_str(), &end);
  if (value->empty() || end != value->c_str() + value->size() || !std::isfinite(number)) {
    throw UsageError("--" + name + " expects a finite number, got '" + *value + "'");
  }
  return number;
}

long long Args::GetInt(const std::string& name, long long fallback) const {
  auto value = Get(name);
  if (!value) return fallback;
  char* end = nullptr;
  const long long number = std::strtoll(value->c_str(), &end, 10);
  if (value->empty() || end != value->c_str() + value->size()) {
    throw UsageError("--" + name + " expects an integer, got '" + *value + "'");
  }
  return number;
}

Args ParseArgs(const std::vector<OptionSpec>& options, const std::vector<std::string>& argv) {
  Args args;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& token = argv[i];
    if (token.rfind("--", 0) != 0 || token == "--") {
      args.positional_.push_back(token);
      continue;
    }
    std::string name = token.substr(2), value;
    bool has_inline_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_inline_value = true;
    }
    const OptionSpec* spec = nullptr;
    for (const auto& option : options) {
      if (option.name == name) spec = &option;
    }
    if (!spec) throw UsageError("unknown option --" + name + " (see --help)");
    if (spec->value.empty()) {
      if (has_inline_value) throw UsageError("--" + name + " takes no value");
      args.values_[name] = "1";
      continue;
    }
    if (!has_inline_value) {
      if (i + 1 >= argv.size()) throw UsageError("--" + name + " needs a value " + spec->value);
      value = argv[++i];
    }
    args.values_[name] = value;
  }
  return args;
}

std::string OptionForField(const Command& command, const std::string& field) {
  // Fields whose option is not their name without a unit: the command line's short names.
  static const std::map<std::string, std::vector<std::string>> kAliases = {
      {"max_frames", {"frames"}},
      {"first_frame", {"first"}},
      {"lk_window_px", {"lk-window"}},
      {"ransac_threshold_px", {"ransac-px"}},
      {"min_track_length", {"min-track"}},
      {"max_point_distance_m", {"max-distance"}},
      {"user_scale_m", {"scale"}},
      {"pose_reference_frames", {"reference-frames"}},
      {"min_points_per_window", {"min-points"}},
      {"sky_max_angle_deg", {"sky-angle"}},
      {"ground_max_source_distance_m", {"ground-distance"}},
      {"line_of_sight_candidates", {"line-of-sight"}},
      {"second_source_candidates", {"second-sources"}},
      {"angle_source_reach", {"angle-reach"}},
      {"sky_lift_max_deg", {"sky-lift"}},
      {"sky_visibility_margin_px", {"sky-margin"}},
      {"neighbour_bracket_reach", {"bracket-reach"}},
      {"neighbour_depth_min", {"neighbour-depth"}},
      {"window_px", {"window", "window-px"}},
      {"view_hfov_deg", {"hfov"}},
      {"inputs_per_location", {"inputs-per-location"}},
      {"truth_radius_m", {"truth-radius"}},
      {"max_features", {"max-features"}},
      {"features_per_bucket", {"features-per-bucket"}},
      {"max_rotation_disagreement_deg", {"max-rotation-disagreement"}},
      {"training_views", {"training-views"}},
      {"training_spacing_m", {"training-spacing"}},
      {"turn_threshold_deg", {"turn-threshold"}},
      {"p_stay", {"p-stay"}},
      {"p_advance", {"p-advance"}},
      {"every_s", {"every"}},
      {"every_m", {"distance"}},
      {"start_time_s", {"start-time"}},
      {"rate_hz", {"rate"}},
  };
  std::vector<std::string> candidates;
  if (auto it = kAliases.find(field); it != kAliases.end()) candidates = it->second;
  // The field with dashes, without its unit suffix and without a leading "max_".
  std::string dashed = field;
  std::replace(dashed.begin(), dashed.end(), '_', '-');
  candidates.push_back(dashed);
  for (const char* unit : {"-m", "-deg", "-px"}) {
    const std::string suffix(unit);
    if (dashed.size() > suffix.size() &&
        dashed.compare(dashed.size() - suffix.size(), suffix.size(), suffix) == 0) {
      candidates.push_back(dashed.substr(0, dashed.size() - suffix.size()));
    }
  }
  for (const std::string& candidate : candidates) {
    for (const OptionSpec& option : command.options) {
      if (option.name == candidate) return option.name;
    }
  }
  return "";
}

std::string UsageMessageForOptionsError(const Command& command, const Args& args,
                                        const std::string& message) {
  const std::string prefix = "option '";
  if (message.rfind(prefix, 0) != 0) return message;
  const std::size_t close = message.find('\'', prefix.size());
  if (close == std::string::npos) return message;
  const std::string field = message.substr(prefix.size(), close - prefix.size());
  // The settings tree names the section ("placement.spacing_m"); the flag sets its field.
  const std::string option = OptionForField(command, field.substr(field.rfind('.') + 1));
  if (option.empty()) return message;
  std::string requirement = message.substr(close + 1);
  while (!requirement.empty() && requirement.front() == ' ') requirement.erase(0, 1);
  std::string typed = "--" + option;
  if (auto value = args.Get(option)) typed += " " + *value;
  return typed + ": " + requirement;
}

std::string OptionValueMessage(const std::string& option, const std::string& value,
                               const std::string& problem) {
  std::string rest = problem;
  const std::string quoted = "'" + value + "': ";
  const std::size_t at = rest.find(quoted);
  if (at != std::string::npos) rest.erase(0, at + quoted.size());
  return "--" + option + " " + value + ": " + rest;
}

std::vector<Command>& MutableCommands() {
  static std::vector<Command> commands;
  return commands;
}

void RegisterCommand(Command command) {
  // Every command reads the pipeline settings tree; its flags override it.
  command.options.push_back(SettingsOptionSpec());
  MutableCommands().push_back(std::move(command));
}
const std::vector<Command>& Commands() { return MutableCommands(); }

namespace {

CancellationToken& InterruptToken() {
  static CancellationToken token;
  return token;
}

std::mutex g_progress_mutex;
bool g_progress_line_open = false;

extern "C" void HandleInterrupt(int) { InterruptToken().Cancel(); }

}  // namespace

Progress MakeTerminalProgress() {
  std::signal(SIGINT, HandleInterrupt);
  std::signal(SIGTERM, HandleInterrupt);
  // On a terminal one line is rewritten in place; into a file or pipe (logs, CI) a line is
  // written per stage and per tenth of the work, so logs stay readable.
  const bool terminal = ::isatty(::fileno(stderr)) != 0;
  return Progress(
      [terminal](double fraction, const std::string& stage) {
        std::lock_guard lock(g_progress_mutex);
        if (terminal) {
          std::fprintf(stderr, "\r%-40.40s %5.1f %%", stage.c_str(), 100.0 * fraction);
          g_progress_line_open = true;
        } else {
          static std::string last_stage;
          static int last_tenth = -1;
          const int tenth = static_cast<int>(std::floor(10.0 * std::clamp(fraction, 0.0, 1.0)));
          if (stage == last_stage && tenth == last_tenth) return;
          last_stage = stage;
          last_tenth = tenth;
          std::fprintf(stderr, "%-40.40s %5.1f %%\n", stage.c_str(), 100.0 * fraction);
        }
        std::fflush(stderr);
      },
      InterruptToken());
}

void FinishTerminalProgress() {
  std::lock_guard lock(g_progress_mutex);
  if (g_progress_line_open) std::fprintf(stderr, "\n");
  g_progress_line_open = false;
}

}  // namespace viewseq::cli
