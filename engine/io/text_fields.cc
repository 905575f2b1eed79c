#include "engine/io/text_fields.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/core/error.h"

namespace viewseq {
namespace {

bool IsBlankChar(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view Trim(std::string_view text) {
  while (!text.empty() && IsBlankChar(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsBlankChar(text.back())) text.remove_suffix(1);
  return text;
}

}  // namespace

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> SplitWhitespace(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlankChar(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsBlankChar(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

std::vector<std::string_view> SplitAt(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    fields.push_back(Trim(
        line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

bool IsBlank(std::string_view line) { return Trim(line).empty(); }

double ParseFiniteDouble(std::string_view token, const std::string& file, int line,
                         const std::string& field) {
  const std::string copy(token);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty()) throw InputError(file, line, field, "is missing");
  if (end != copy.c_str() + copy.size()) {
    throw InputError(file, line, field, "'" + copy + "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw InputError(file, line, field, "'" + copy + "' is not a finite number");
  }
  return value;
}

long long ParseInteger(std::string_view token, const std::string& file, int line,
                       const std::string& field, long long minimum, long long maximum) {
  long long value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty()) throw InputError(file, line, field, "is missing");
  if (error != std::errc() || end != token.data() + token.size()) {
    throw InputError(file, line, field, "'" + std::string(token) + "' is not an integer");
  }
  if (value < minimum || value > maximum) {
    throw InputError(file, line, field,
                     std::to_string(value) + " is outside [" + std::to_string(minimum) + ", " +
                         std::to_string(maximum) + "]");
  }
  return value;
}

std::string FormatDouble(double value) {
  char buffer[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

}  // namespace viewseq
