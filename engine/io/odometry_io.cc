#include "engine/io/odometry_io.h"

#include <cmath>
#include <cstdio>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/text_fields.h"

namespace viewseq {

std::vector<OdometrySample> ParseOdometryCsv(const std::string& text,
                                             const std::string& file_name) {
  static const char* kFields[] = {"timestamp", "x", "y", "yaw"};
  const auto lines = SplitLines(text);
  if (lines.empty() || IsBlank(lines[0])) {
    throw InputError(file_name, 1, "header", "missing header line 'timestamp,x,y,yaw'");
  }
  const auto header = SplitAt(lines[0], ',');
  bool header_ok = header.size() == 4;
  for (std::size_t k = 0; header_ok && k < 4; ++k) header_ok = header[k] == kFields[k];
  if (!header_ok) {
    throw InputError(file_name, 1, "header",
                     "expected 'timestamp,x,y,yaw', found '" + std::string(lines[0]) + "'");
  }
  // Blank lines are allowed only at the end.
  std::size_t last = lines.size();
  while (last > 1 && IsBlank(lines[last - 1])) --last;
  std::vector<OdometrySample> samples;
  samples.reserve(last);
  for (std::size_t i = 1; i < last; ++i) {
    const int line_number = static_cast<int>(i) + 1;
    if (IsBlank(lines[i])) {
      throw InputError(file_name, line_number, "timestamp", "blank line before the last row");
    }
    const auto fields = SplitAt(lines[i], ',');
    if (fields.size() != 4) {
      throw InputError(file_name, line_number, fields.size() < 4 ? kFields[fields.size()] : "yaw",
                       "expected 4 comma-separated values, found " + std::to_string(fields.size()));
    }
    OdometrySample sample;
    sample.timestamp = ParseFiniteDouble(fields[0], file_name, line_number, "timestamp");
    sample.x = ParseFiniteDouble(fields[1], file_name, line_number, "x");
    sample.y = ParseFiniteDouble(fields[2], file_name, line_number, "y");
    sample.yaw = ParseFiniteDouble(fields[3], file_name, line_number, "yaw");
    if (!samples.empty() && sample.timestamp < samples.back().timestamp) {
      throw InputError(file_name, line_number, "timestamp", "timestamps must not decrease");
    }
    samples.push_back(sample);
  }
  return samples;
}

std::vector<OdometrySample> ReadOdometryCsv(const std::filesystem::path& path) {
  return ParseOdometryCsv(ReadFileToString(path), path.string());
}

std::string FormatOdometryCsv(const std::vector<OdometrySample>& samples) {
  std::string text = "timestamp,x,y,yaw\n";
  char buffer[160];
  for (const OdometrySample& s : samples) {
    std::snprintf(buffer, sizeof buffer, "%.6f,%.17g,%.17g,%.17g\n", s.timestamp, s.x, s.y, s.yaw);
    text += buffer;
  }
  return text;
}

void WriteOdometryCsv(const std::filesystem::path& path,
                      const std::vector<OdometrySample>& samples) {
  WriteFileAtomically(path, FormatOdometryCsv(samples));
}

double OdometryPathLength(const std::vector<OdometrySample>& samples) {
  double length = 0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    length += std::hypot(samples[i].x - samples[i - 1].x, samples[i].y - samples[i - 1].y);
  }
  return length;
}

}  // namespace viewseq
