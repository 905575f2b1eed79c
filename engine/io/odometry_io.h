#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/dataset.h"

namespace viewseq {

// odometry.csv: a header line `timestamp,x,y,yaw` then one row per frame with four finite
// numbers (seconds, metres, metres, radians counter-clockwise from +x). Blank lines at the end
// are ignored.
//
// Throws InputError naming file, line and field when the header is missing or different, a
// row has the wrong number of values, or a value is not a finite number; timestamps must not
// decrease. `file_name` is used in messages.
std::vector<OdometrySample> ParseOdometryCsv(const std::string& text, const std::string& file_name);
// Throws IoError when the file cannot be read, InputError as above.
std::vector<OdometrySample> ReadOdometryCsv(const std::filesystem::path& path);

std::string FormatOdometryCsv(const std::vector<OdometrySample>& samples);
// Atomic write; throws IoError.
void WriteOdometryCsv(const std::filesystem::path& path,
                      const std::vector<OdometrySample>& samples);

// Length in metres of the planar odometry path.
double OdometryPathLength(const std::vector<OdometrySample>& samples);

}  // namespace viewseq
