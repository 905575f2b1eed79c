#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace viewseq {

struct PointColor {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const PointColor& other) const = default;
};

// A point cloud: positions with optional colours (empty, or one per position).
struct PointCloud {
  std::vector<Eigen::Vector3d> positions;
  std::vector<PointColor> colors;

  bool HasColors() const { return !colors.empty(); }
};

// Writes a binary little-endian PLY with one `vertex` element of `float x, y, z` and, when
// the cloud has colours, `uchar red, green, blue` (opens in CloudCompare and MeshLab).
// Positions are stored as 32-bit floats. Atomic; throws IoError, and InputError when colours
// are present but their count differs from the positions'.
void WritePly(const std::filesystem::path& path, const PointCloud& cloud);

// Reads a PLY in binary_little_endian or ascii format. The vertex element must have float or
// double x, y, z; red, green, blue (uchar) are read when present; other vertex properties and
// other elements (e.g. faces) are skipped. Throws IoError when unreadable and InputError naming
// the file, the line (header and ascii body) and the field for: a missing `ply` magic or
// `format` line, an unsupported format or property type, missing x/y/z, a body shorter than
// the declared vertex count, or non-finite coordinates.
PointCloud ReadPly(const std::filesystem::path& path);

}  // namespace viewseq
