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

// The file's text lines, numbered from 1, with the offset of the first byte not yet read.
class PlyLines {
 public:
  explicit PlyLines(const std::string& data) : data_(data) {}

  std::optional<std::string_view> Next() {
    if (position_ >= data_.size()) return std::nullopt;
    std::size_t end = data_.find('\n', position_);
    if (end == std::string::npos) end = data_.size();
    std::string_view line(data_.data() + position_, end - position_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    position_ = std::min(end + 1, data_.size() + 1);
    ++line_number_;
    return line;
  }
  std::size_t position() const { return position_; }
  int line_number() const { return line_number_; }

 private:
  const std::string& data_;
  std::size_t position_ = 0;
  int line_number_ = 0;
};

struct PlyHeader {
  std::string format;  // binary_little_endian or ascii
  std::vector<PlyElement> elements;
};

// `element NAME COUNT`.
PlyElement ParseElementLine(const std::vector<std::string_view>& words, const std::string& file,
                            int line_number) {
  if (words.size() != 3)
    throw InputError(file, line_number, "element", "expected 'element NAME COUNT'");
  PlyElement element;
  element.name = std::string(words[1]);
  element.count =
      ParseInteger(words[2], file, line_number, "element " + element.name, 0, 2000000000LL);
  element.line = line_number;
  return element;
}

// `property TYPE NAME` or `property list COUNT_TYPE TYPE NAME`.
PlyProperty ParsePropertyLine(const std::vector<std::string_view>& words, const std::string& file,
                              int line_number) {
  PlyProperty property;
  if (words.size() == 5 && words[1] == "list") {
    const auto count_type = ParsePlyType(words[2]);
    const auto type = ParsePlyType(words[3]);
    if (!count_type || !type) throw InputError(file, line_number, "property", "unknown list type");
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
  return property;
}

// The header: text lines from "ply" up to and including "end_header".
PlyHeader ReadPlyHeader(PlyLines& lines, const std::string& file) {
  const auto magic = lines.Next();
  if (!magic || *magic != "ply") throw InputError(file, 1, "magic", "not a PLY file (no 'ply')");
  PlyHeader header;
  bool header_done = false;
  while (auto line = lines.Next()) {
    const int line_number = lines.line_number();
    const auto words = SplitWhitespace(*line);
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "end_header") {
      header_done = true;
      break;
    }
    if (words[0] == "format") {
      if (words.size() != 3)
        throw InputError(file, line_number, "format", "expected 'format TYPE 1.0'");
      header.format = std::string(words[1]);
      if (header.format != "binary_little_endian" && header.format != "ascii") {
        throw InputError(
            file, line_number, "format",
            "'" + header.format + "' is not supported (binary_little_endian or ascii)");
      }
    } else if (words[0] == "element") {
      header.elements.push_back(ParseElementLine(words, file, line_number));
    } else if (words[0] == "property") {
      if (header.elements.empty())
        throw InputError(file, line_number, "property", "property before any element");
      header.elements.back().properties.push_back(ParsePropertyLine(words, file, line_number));
    } else {
      throw InputError(file, line_number, "header",
                       "unknown keyword '" + std::string(words[0]) + "'");
    }
  }
  if (!header_done)
    throw InputError(file, lines.line_number(), "end_header", "header has no 'end_header'");
  if (header.format.empty()) throw InputError(file, 2, "format", "header has no 'format' line");
  return header;
}

// Where the vertex element is and which of its properties are the coordinates and colours.
struct VertexLayout {
  std::size_t element = 0;  // index in the header's elements
  int x = -1, y = -1, z = -1, r = -1, g = -1, b = -1;
  bool HasColors() const { return r >= 0 && g >= 0 && b >= 0; }
};

// Finds the vertex element and its x, y, z (float or double) and colour properties.
VertexLayout FindVertexLayout(const PlyHeader& header, const std::string& file,
                              int header_end_line) {
  const auto vertex_it = std::find_if(header.elements.begin(), header.elements.end(),
                                      [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex_it == header.elements.end())
    throw InputError(file, header_end_line, "vertex", "no 'element vertex'");
  VertexLayout layout;
  layout.element = static_cast<std::size_t>(vertex_it - header.elements.begin());
  const PlyElement& vertex = *vertex_it;
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    const PlyProperty& p = vertex.properties[k];
    const int index = static_cast<int>(k);
    if (p.is_list) continue;
    if (p.name == "x") layout.x = index;
    if (p.name == "y") layout.y = index;
    if (p.name == "z") layout.z = index;
    if (p.name == "red" || p.name == "r" || p.name == "diffuse_red") layout.r = index;
    if (p.name == "green" || p.name == "g" || p.name == "diffuse_green") layout.g = index;
    if (p.name == "blue" || p.name == "b" || p.name == "diffuse_blue") layout.b = index;
  }
  for (auto [index, name] : {std::pair{layout.x, "x"}, {layout.y, "y"}, {layout.z, "z"}}) {
    if (index < 0)
      throw InputError(file, vertex.line, std::string("vertex.") + name, "property is missing");
  }
  for (int index : {layout.x, layout.y, layout.z}) {
    const PlyType type = vertex.properties[index].type;
    if (type != PlyType::kFloat32 && type != PlyType::kFloat64) {
      throw InputError(file, vertex.line, "vertex." + vertex.properties[index].name,
                       "coordinates must be float or double");
    }
  }
  return layout;
}

// Collects the vertices: each call of Add takes one vertex's property values.
class VertexSink {
 public:
  // Reserves no more than the body can hold: an ASCII vertex takes at least two bytes per
  // property ("0 "), a binary one its stride. The declared count alone decides nothing.
  VertexSink(const std::string& file, const PlyElement& vertex, const VertexLayout& layout,
             bool ascii, std::size_t body_bytes)
      : file_(file), layout_(layout), values_(vertex.properties.size()) {
    std::size_t min_vertex_bytes = 0;
    for (const PlyProperty& p : vertex.properties) min_vertex_bytes += ascii ? 2 : SizeOf(p.type);
    const std::size_t plausible = std::min(static_cast<std::size_t>(vertex.count),
                                           body_bytes / std::max<std::size_t>(1, min_vertex_bytes));
    cloud_.positions.reserve(plausible);
    if (layout.HasColors()) cloud_.colors.reserve(plausible);
  }

  // The values of the vertex being read, one per property.
  std::vector<double>& values() { return values_; }
  // Stores vertex `i` from values(); `line` names it in errors (0 in binary files).
  void Add(long long i, int line) {
    const Eigen::Vector3d p(values_[layout_.x], values_[layout_.y], values_[layout_.z]);
    if (!p.allFinite()) {
      throw InputError(file_, line, "vertex " + std::to_string(i), "coordinates are not finite");
    }
    cloud_.positions.push_back(p);
    if (layout_.HasColors()) {
      cloud_.colors.push_back(
          {ToColor(values_[layout_.r]), ToColor(values_[layout_.g]), ToColor(values_[layout_.b])});
    }
  }
  PointCloud Take() { return std::move(cloud_); }

 private:
  const std::string& file_;
  VertexLayout layout_;
  std::vector<double> values_;
  PointCloud cloud_;
};

// An ASCII body: elements before the vertex element are skipped line by line, then one vertex
// per line (list properties skipped).
void ReadAsciiVertices(PlyLines& lines, const PlyHeader& header, const VertexLayout& layout,
                       const std::string& file, VertexSink& sink) {
  for (std::size_t e = 0; e < layout.element; ++e) {
    for (long long i = 0; i < header.elements[e].count; ++i) {
      if (!lines.Next())
        throw InputError(file, lines.line_number(), header.elements[e].name, "file ends early");
    }
  }
  const PlyElement& vertex = header.elements[layout.element];
  for (long long i = 0; i < vertex.count; ++i) {
    const auto line = lines.Next();
    if (!line) {
      throw InputError(file, lines.line_number() + 1, "vertex",
                       "file ends after " + std::to_string(i) + " of " +
                           std::to_string(vertex.count) + " vertices");
    }
    const int line_number = lines.line_number();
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
      sink.values()[k] = ParseFiniteDouble(words[w++], file, line_number, field);
    }
    sink.Add(i, line_number);
  }
}

// The bytes of one element of fixed size; list properties are refused.
std::size_t FixedStride(const PlyElement& element, const std::string& file) {
  std::size_t stride = 0;
  for (const PlyProperty& p : element.properties) {
    if (p.is_list) {
      throw InputError(file, element.line, element.name,
                       "list properties before the vertex element are not supported");
    }
    stride += SizeOf(p.type);
  }
  return stride;
}

// A binary little-endian body starting at `offset`: elements before the vertex element are
// skipped by their stride, then the vertices, which must all be in the file.
void ReadBinaryVertices(const std::string& data, std::size_t offset, const PlyHeader& header,
                        const VertexLayout& layout, const std::string& file, VertexSink& sink) {
  for (std::size_t e = 0; e < layout.element; ++e) {
    offset +=
        FixedStride(header.elements[e], file) * static_cast<std::size_t>(header.elements[e].count);
  }
  const PlyElement& vertex = header.elements[layout.element];
  for (const PlyProperty& p : vertex.properties) {
    if (p.is_list) {
      throw InputError(file, vertex.line, "vertex." + p.name,
                       "list properties in the vertex element are not supported");
    }
  }
  const std::size_t stride = FixedStride(vertex, file);
  const std::size_t needed = offset + stride * static_cast<std::size_t>(vertex.count);
  if (needed > data.size()) {
    const std::size_t available = data.size() > offset ? (data.size() - offset) / stride : 0;
    throw InputError(file, 0, "vertex",
                     "file ends after " + std::to_string(available) + " of " +
                         std::to_string(vertex.count) + " vertices");
  }
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(data.data());
  for (long long i = 0; i < vertex.count; ++i) {
    for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
      sink.values()[k] = Decode(vertex.properties[k].type, bytes + offset);
      offset += SizeOf(vertex.properties[k].type);
    }
    sink.Add(i, 0);
  }
}

PointCloud ReadPlyBody(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = ReadFileToString(path);
  PlyLines lines(data);
  const PlyHeader header = ReadPlyHeader(lines, file);
  const VertexLayout layout = FindVertexLayout(header, file, lines.line_number());
  const bool ascii = header.format == "ascii";
  const std::size_t body_bytes =
      data.size() > lines.position() ? data.size() - lines.position() : 0;
  VertexSink sink(file, header.elements[layout.element], layout, ascii, body_bytes);
  if (ascii) {
    ReadAsciiVertices(lines, header, layout, file, sink);
  } else {
    ReadBinaryVertices(data, lines.position(), header, layout, file, sink);
  }
  return sink.Take();
}

}  // namespace

PointCloud ReadPly(const std::filesystem::path& path) {
  return NameInputOnBadAlloc(path.string(), [&] { return ReadPlyBody(path); });
}

}  // namespace viewseq
