#include "engine/io/ply_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> ParsePlyType(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::kInt8;
  if (name == "uchar" || name == "uint8") return PlyType::kUint8;
  if (name == "short" || name == "int16") return PlyType::kInt16;
  if (name == "ushort" || name == "uint16") return PlyType::kUint16;
  if (name == "int" || name == "int32") return PlyType::kInt32;
  if (name == "uint" || name == "uint32") return PlyType::kUint32;
  if (name == "float" || name == "float32") return PlyType::kFloat32;
  if (name == "double" || name == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

std::size_t SizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

// Decodes one little-endian value (the engine targets little-endian machines; the byte copy
// keeps it free of alignment assumptions).
double Decode(PlyType type, const unsigned char* data) {
  switch (type) {
    case PlyType::kInt8: {
      std::int8_t v;
      std::memcpy(&v, data, 1);
      return v;
    }
    case PlyType::kUint8:
      return data[0];
    case PlyType::kInt16: {
      std::int16_t v;
      std::memcpy(&v, data, 2);
      return v;
    }
    case PlyType::kUint16: {
      std::uint16_t v;
      std::memcpy(&v, data, 2);
      return v;
    }
    case PlyType::kInt32: {
      std::int32_t v;
      std::memcpy(&v, data, 4);
      return v;
    }
    case PlyType::kUint32: {
      std::uint32_t v;
      std::memcpy(&v, data, 4);
      return v;
    }
    case PlyType::kFloat32: {
      float v;
      std::memcpy(&v, data, 4);
      return v;
    }
    case PlyType::kFloat64: {
      double v;
      std::memcpy(&v, data, 8);
      return v;
    }
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
  int line = 0;
};

std::uint8_t ToColor(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

}  // namespace

void WritePly(const std::filesystem::path& path, const PointCloud& cloud) {
  if (cloud.HasColors() && cloud.colors.size() != cloud.positions.size()) {
    throw InputError(path.string(), 0, "colors",
                     std::to_string(cloud.colors.size()) + " colours for " +
                         std::to_string(cloud.positions.size()) + " points");
  }
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by viewseq\n";
  header += "element vertex " + std::to_string(cloud.positions.size()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (cloud.HasColors()) {
    header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  }
  header += "end_header\n";
  const std::size_t stride = 12 + (cloud.HasColors() ? 3 : 0);
  std::string bytes = header;
  bytes.resize(header.size() + stride * cloud.positions.size());
  char* out = bytes.data() + header.size();
  for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
    const float xyz[3] = {static_cast<float>(cloud.positions[i].x()),
                          static_cast<float>(cloud.positions[i].y()),
                          static_cast<float>(cloud.positions[i].z())};
    std::memcpy(out, xyz, 12);
    out += 12;
    if (cloud.HasColors()) {
      out[0] = static_cast<char>(cloud.colors[i].r);
      out[1] = static_cast<char>(cloud.colors[i].g);
      out[2] = static_cast<char>(cloud.colors[i].b);
      out += 3;
    }
  }
  WriteFileAtomically(path, bytes);
}

namespace {

PointCloud ReadPlyBody(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = ReadFileToString(path);
  // Header: text lines up to and including "end_header".
  std::size_t position = 0;
  int line_number = 0;
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (position >= data.size()) return std::nullopt;
    std::size_t end = data.find('\n', position);
    if (end == std::string::npos) end = data.size();
    std::string_view line(data.data() + position, end - position);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    position = std::min(end + 1, data.size() + 1);
    ++line_number;
    return line;
  };
  const auto magic = next_line();
  if (!magic || *magic != "ply") throw InputError(file, 1, "magic", "not a PLY file (no 'ply')");
  std::string format;
  std::vector<PlyElement> elements;
  bool header_done = false;
  while (auto line = next_line()) {
    const auto words = SplitWhitespace(*line);
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") {
      header_done = true;
      break;
    }
    if (words[0] == "format") {
      if (words.size() != 3)
        throw InputError(file, line_number, "format", "expected 'format TYPE 1.0'");
      format = std::string(words[1]);
      if (format != "binary_little_endian" && format != "ascii") {
        throw InputError(file, line_number, "format",
                         "'" + format + "' is not supported (binary_little_endian or ascii)");
      }
    } else if (words[0] == "element") {
      if (words.size() != 3)
        throw InputError(file, line_number, "element", "expected 'element NAME COUNT'");
      PlyElement element;
      element.name = std::string(words[1]);
      element.count =
          ParseInteger(words[2], file, line_number, "element " + element.name, 0, 2000000000LL);
      element.line = line_number;
      elements.push_back(element);
    } else if (words[0] == "property") {
      if (elements.empty())
        throw InputError(file, line_number, "property", "property before any element");
      PlyProperty property;
      if (words.size() == 5 && words[1] == "list") {
        const auto count_type = ParsePlyType(words[2]);
        const auto type = ParsePlyType(words[3]);
        if (!count_type || !type)
          throw InputError(file, line_number, "property", "unknown list type");
        property.is_list = true;
        property.count_type = *count_type;
        property.type = *type;
        property.name = std::string(words[4]);
      } else if (words.size() == 3) {
        const auto type = ParsePlyType(words[1]);
        if (!type) {
          throw InputError(file, line_number, "property " + std::string(words[2]),
                           "unknown type '" + std::string(words[1]) + "'");
        }
        property.type = *type;
        property.name = std::string(words[2]);
      } else {
        throw InputError(file, line_number, "property", "expected 'property TYPE NAME'");
      }
      elements.back().properties.push_back(property);
    } else {
      throw InputError(file, line_number, "header",
                       "unknown keyword '" + std::string(words[0]) + "'");
    }
  }
  if (!header_done) throw InputError(file, line_number, "end_header", "header has no 'end_header'");
  if (format.empty()) throw InputError(file, 2, "format", "header has no 'format' line");
  const bool ascii = format == "ascii";

  auto vertex_it = std::find_if(elements.begin(), elements.end(),
                                [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex_it == elements.end())
    throw InputError(file, line_number, "vertex", "no 'element vertex'");
  const PlyElement& vertex = *vertex_it;
  int index_x = -1, index_y = -1, index_z = -1, index_r = -1, index_g = -1, index_b = -1;
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    const PlyProperty& p = vertex.properties[k];
    const int index = static_cast<int>(k);
    if (p.is_list) continue;
    if (p.name == "x") index_x = index;
    if (p.name == "y") index_y = index;
    if (p.name == "z") index_z = index;
    if (p.name == "red" || p.name == "r" || p.name == "diffuse_red") index_r = index;
    if (p.name == "green" || p.name == "g" || p.name == "diffuse_green") index_g = index;
    if (p.name == "blue" || p.name == "b" || p.name == "diffuse_blue") index_b = index;
  }
  for (auto [index, name] : {std::pair{index_x, "x"}, {index_y, "y"}, {index_z, "z"}}) {
    if (index < 0)
      throw InputError(file, vertex.line, std::string("vertex.") + name, "property is missing");
  }
  for (int index : {index_x, index_y, index_z}) {
    const PlyType type = vertex.properties[index].type;
    if (type != PlyType::kFloat32 && type != PlyType::kFloat64) {
      throw InputError(file, vertex.line, "vertex." + vertex.properties[index].name,
                       "coordinates must be float or double");
    }
  }
  const bool has_colors = index_r >= 0 && index_g >= 0 && index_b >= 0;

  PointCloud cloud;
  // Reserve no more than the body can hold: an ASCII vertex takes at least two bytes per
  // property ("0 "), a binary one its stride. The declared count alone decides nothing.
  std::size_t min_vertex_bytes = 0;
  for (const PlyProperty& p : vertex.properties) min_vertex_bytes += ascii ? 2 : SizeOf(p.type);
  const std::size_t body_bytes = data.size() > position ? data.size() - position : 0;
  const std::size_t plausible = std::min(static_cast<std::size_t>(vertex.count),
                                         body_bytes / std::max<std::size_t>(1, min_vertex_bytes));
  cloud.positions.reserve(plausible);
  if (has_colors) cloud.colors.reserve(plausible);
  std::vector<double> values(vertex.properties.size());
  auto store = [&](long long i, int line) {
    const Eigen::Vector3d p(values[index_x], values[index_y], values[index_z]);
    if (!p.allFinite()) {
      throw InputError(file, line, "vertex " + std::to_string(i), "coordinates are not finite");
    }
    cloud.positions.push_back(p);
    if (has_colors) {
      cloud.colors.push_back(
          {ToColor(values[index_r]), ToColor(values[index_g]), ToColor(values[index_b])});
    }
  };

  if (ascii) {
    // Elements before the vertex element are skipped line by line.
    for (auto it = elements.begin(); it != vertex_it; ++it) {
      for (long long i = 0; i < it->count; ++i) {
        if (!next_line()) throw InputError(file, line_number, it->name, "file ends early");
      }
    }
    for (long long i = 0; i < vertex.count; ++i) {
      const auto line = next_line();
      if (!line) {
        throw InputError(file, line_number + 1, "vertex",
                         "file ends after " + std::to_string(i) + " of " +
                             std::to_string(vertex.count) + " vertices");
      }
      const auto words = SplitWhitespace(*line);
      std::size_t w = 0;
      for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
        const PlyProperty& p = vertex.properties[k];
        const std::string field = "vertex." + p.name;
        if (w >= words.size()) throw InputError(file, line_number, field, "value is missing");
        if (p.is_list) {
          const long long n = ParseInteger(words[w++], file, line_number, field, 0, 1 << 20);
          w += static_cast<std::size_t>(n);
          continue;
        }
        values[k] = ParseFiniteDouble(words[w++], file, line_number, field);
      }
      store(i, line_number);
    }
    return cloud;
  }

  // Binary body.
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(data.data());
  std::size_t offset = position;
  auto fixed_stride = [&](const PlyElement& element) -> std::size_t {
    std::size_t stride = 0;
    for (const PlyProperty& p : element.properties) {
      if (p.is_list) {
        throw InputError(file, element.line, element.name,
                         "list properties before the vertex element are not supported");
      }
      stride += SizeOf(p.type);
    }
    return stride;
  };
  for (auto it = elements.begin(); it != vertex_it; ++it) {
    offset += fixed_stride(*it) * static_cast<std::size_t>(it->count);
  }
  for (const PlyProperty& p : vertex.properties) {
    if (p.is_list) {
      throw InputError(file, vertex.line, "vertex." + p.name,
                       "list properties in the vertex element are not supported");
    }
  }
  const std::size_t stride = fixed_stride(vertex);
  const std::size_t needed = offset + stride * static_cast<std::size_t>(vertex.count);
  if (needed > data.size()) {
    const std::size_t available = data.size() > offset ? (data.size() - offset) / stride : 0;
    throw InputError(file, 0, "vertex",
                     "file ends after " + std::to_string(available) + " of " +
                         std::to_string(vertex.count) + " vertices");
  }
  for (long long i = 0; i < vertex.count; ++i) {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      values[k] = Decode(vertex.properties[k].type, bytes + offset);
      offset += SizeOf(vertex.properties[k].type);
    }
    store(i, 0);
  }
  return cloud;
}

}  // namespace

PointCloud ReadPly(const std::filesystem::path& path) {
  return NameInputOnBadAlloc(path.string(), [&] { return ReadPlyBody(path); });
}

}  // namespace viewseq
