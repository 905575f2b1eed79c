#pragma once

#include <functional>
#include <string>

namespace viewseq {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

// Receives every message the engine logs. Installed once by the application (the command
// line prints to stderr, the studio feeds its log dock). May be called from any thread.
using LogSink = std::function<void(LogLevel level, const std::string& message)>;

// Replaces the sink; an empty sink discards messages (the default). Thread-safe.
void SetLogSink(LogSink sink);

// Sends a message to the installed sink. Thread-safe.
void Log(LogLevel level, const std::string& message);
inline void LogDebug(const std::string& message) { Log(LogLevel::kDebug, message); }
inline void LogInfo(const std::string& message) { Log(LogLevel::kInfo, message); }
inline void LogWarning(const std::string& message) { Log(LogLevel::kWarning, message); }
inline void LogError(const std::string& message) { Log(LogLevel::kError, message); }

const char* LogLevelName(LogLevel level);

}  // namespace viewseq
