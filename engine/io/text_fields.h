#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace viewseq {

// Helpers for the line-based readers of this module (TUM, CSV, Strecha, ASCII PLY).

// Splits text into lines without their terminators ('\n' or "\r\n"); a final line without a
// terminator is kept, a trailing empty line after the last '\n' is not.
std::vector<std::string_view> SplitLines(std::string_view text);

// Splits a line at runs of spaces and tabs (leading and trailing blanks ignored).
std::vector<std::string_view> SplitWhitespace(std::string_view line);

// Splits a line at every `separator` (empty fields are kept); fields are trimmed of blanks.
std::vector<std::string_view> SplitAt(std::string_view line, char separator);

// True when the line has only blanks.
bool IsBlank(std::string_view line);

// Parses a finite decimal number (the whole token). Throws InputError naming file, line and
// field otherwise.
double ParseFiniteDouble(std::string_view token, const std::string& file, int line,
                         const std::string& field);

// Parses a decimal integer in [minimum, maximum] (the whole token). Throws InputError.
long long ParseInteger(std::string_view token, const std::string& file, int line,
                       const std::string& field, long long minimum, long long maximum);

// Shortest text that reads back to the same double ("%.17g" trimmed by round trip).
std::string FormatDouble(double value);

}  // namespace viewseq
