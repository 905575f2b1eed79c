#include "engine/io/colmap_io.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string_view>
#include <unordered_map>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

struct ModelInfo {
  const char* name;
  int id;
  int params;
};

// COLMAP's camera models (src/colmap/sensor/models.h), with their numbers in the binary files.
constexpr ModelInfo kModels[] = {
    {"SIMPLE_PINHOLE", 0, 3},
    {"PINHOLE", 1, 4},
    {"SIMPLE_RADIAL", 2, 4},
    {"RADIAL", 3, 5},
    {"OPENCV", 4, 8},
    {"OPENCV_FISHEYE", 5, 8},
    {"FULL_OPENCV", 6, 12},
    {"FOV", 7, 5},
    {"SIMPLE_RADIAL_FISHEYE", 8, 4},
    {"RADIAL_FISHEYE", 9, 5},
    {"THIN_PRISM_FISHEYE", 10, 12},
    {"RAD_TAN_THIN_PRISM_FISHEYE", 11, 16},
};

int ModelId(const std::string& name) {
  for (const ModelInfo& m : kModels) {
    if (name == m.name) return m.id;
  }
  return -1;
}

std::string JoinNames() {
  std::string all;
  for (const ModelInfo& m : kModels) all += (all.empty() ? "" : ", ") + std::string(m.name);
  return all;
}

Rigid3d PoseFromValues(double qw, double qx, double qy, double qz, double tx, double ty, double tz,
                       const std::string& file, int line) {
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  if (!(q.norm() > 1e-9)) throw InputError(file, line, "QW", "quaternion has zero norm");
  return Rigid3d(q, Eigen::Vector3d(tx, ty, tz));
}

// Cross-references of a parsed model: every id it refers to exists.
void CheckReferences(ColmapModel* model, const std::string& images_file,
                     const std::string& points_file) {
  std::set<std::uint32_t> camera_ids;
  for (const ColmapCamera& c : model->cameras) camera_ids.insert(c.id);
  std::unordered_map<std::int64_t, std::size_t> point_index;
  for (std::size_t i = 0; i < model->points.size(); ++i) {
    if (!point_index.emplace(model->points[i].id, i).second) {
      throw InputError(points_file, 0, "POINT3D_ID",
                       "point " + std::to_string(model->points[i].id) + " appears twice");
    }
  }
  std::unordered_map<std::uint32_t, std::size_t> image_index;
  for (std::size_t i = 0; i < model->images.size(); ++i) {
    const ColmapImage& image = model->images[i];
    if (!image_index.emplace(image.id, i).second) {
      throw InputError(images_file, 0, "IMAGE_ID",
                       "image " + std::to_string(image.id) + " appears twice");
    }
    if (!camera_ids.count(image.camera_id)) {
      throw InputError(images_file, 0, "CAMERA_ID",
                       "image " + std::to_string(image.id) + " ('" + image.name +
                           "') uses camera " + std::to_string(image.camera_id) +
                           ", which is not in the cameras file");
    }
    for (const ColmapPoint2D& p : image.points2d) {
      if (p.point3d_id != -1 && !point_index.count(p.point3d_id)) {
        throw InputError(images_file, 0, "POINTS2D",
                         "image " + std::to_string(image.id) + " refers to point " +
                             std::to_string(p.point3d_id) + ", which is not in the points file");
      }
    }
  }
  for (const ColmapPoint3D& p : model->points) {
    for (const ColmapTrackElement& t : p.track) {
      const auto found = image_index.find(t.image_id);
      if (found == image_index.end()) {
        throw InputError(points_file, 0, "TRACK",
                         "point " + std::to_string(p.id) + " is seen by image " +
                             std::to_string(t.image_id) + ", which is not in the images file");
      }
      if (t.point2d_index >= model->images[found->second].points2d.size()) {
        throw InputError(points_file, 0, "TRACK",
                         "point " + std::to_string(p.id) + " names 2D point " +
                             std::to_string(t.point2d_index) + " of image " +
                             std::to_string(t.image_id) + ", which has only " +
                             std::to_string(model->images[found->second].points2d.size()));
      }
    }
  }
}

void CheckCamera(const ColmapCamera& camera, const std::string& file, int line) {
  const int expected = ColmapModelParamCount(camera.model);
  if (expected < 0) {
    throw InputError(file, line, "MODEL",
                     "'" + camera.model + "' is not a COLMAP camera model (" + JoinNames() + ")");
  }
  if (static_cast<int>(camera.params.size()) != expected) {
    throw InputError(file, line, "PARAMS",
                     camera.model + " has " + std::to_string(expected) + " parameters, found " +
                         std::to_string(camera.params.size()));
  }
}

// A little-endian reader of one binary file that refuses to read past its end.
class BinaryReader {
 public:
  BinaryReader(const std::string& bytes, std::string file)
      : bytes_(bytes), file_(std::move(file)) {}

  template <typename T>
  T Read(const std::string& field) {
    if (bytes_.size() - offset_ < sizeof(T)) {
      throw InputError(file_, 0, field,
                       "file ends at byte " + std::to_string(bytes_.size()) + " inside " + field);
    }
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  double ReadFinite(const std::string& field) {
    const double value = Read<double>(field);
    if (!std::isfinite(value)) throw InputError(file_, 0, field, "not a finite number");
    return value;
  }
  std::string ReadString(const std::string& field) {
    const std::size_t end = bytes_.find('\0', offset_);
    if (end == std::string::npos) throw InputError(file_, 0, field, "name without its end");
    std::string text = bytes_.substr(offset_, end - offset_);
    offset_ = end + 1;
    return text;
  }
  // A count of records of at least `min_bytes` each, checked against what is left of the
  // file before anything is allocated for it.
  std::size_t ReadCount(const std::string& field, std::size_t min_bytes) {
    const std::uint64_t count = Read<std::uint64_t>(field);
    const std::size_t left = bytes_.size() - offset_;
    if (min_bytes > 0 && count > left / min_bytes) {
      throw InputError(file_, 0, field,
                       "declares " + std::to_string(count) + " records but only " +
                           std::to_string(left) + " bytes follow");
    }
    return static_cast<std::size_t>(count);
  }
  bool AtEnd() const { return offset_ == bytes_.size(); }
  const std::string& file() const { return file_; }

 private:
  const std::string& bytes_;
  std::string file_;
  std::size_t offset_ = 0;
};

template <typename T>
void Append(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out->append(bytes, sizeof(T));
}

std::string FormatCamerasBinary(const ColmapModel& model) {
  std::string out;
  Append<std::uint64_t>(&out, model.cameras.size());
  for (const ColmapCamera& c : model.cameras) {
    Append<std::uint32_t>(&out, c.id);
    Append<std::int32_t>(&out, ModelId(c.model));
    Append<std::uint64_t>(&out, static_cast<std::uint64_t>(c.width));
    Append<std::uint64_t>(&out, static_cast<std::uint64_t>(c.height));
    for (double p : c.params) Append<double>(&out, p);
  }
  return out;
}

std::string FormatImagesBinary(const ColmapModel& model) {
  std::string out;
  Append<std::uint64_t>(&out, model.images.size());
  for (const ColmapImage& image : model.images) {
    Append<std::uint32_t>(&out, image.id);
    const Eigen::Quaterniond& q = image.cam_from_world.rotation;
    for (double v : {q.w(), q.x(), q.y(), q.z()}) Append<double>(&out, v);
    const Eigen::Vector3d& t = image.cam_from_world.translation;
    for (double v : {t.x(), t.y(), t.z()}) Append<double>(&out, v);
    Append<std::uint32_t>(&out, image.camera_id);
    out += image.name;
    out += '\0';
    Append<std::uint64_t>(&out, image.points2d.size());
    for (const ColmapPoint2D& p : image.points2d) {
      Append<double>(&out, p.xy.x());
      Append<double>(&out, p.xy.y());
      Append<std::int64_t>(&out, p.point3d_id);
    }
  }
  return out;
}

std::string FormatPointsBinary(const ColmapModel& model) {
  std::string out;
  Append<std::uint64_t>(&out, model.points.size());
  for (const ColmapPoint3D& p : model.points) {
    Append<std::uint64_t>(&out, static_cast<std::uint64_t>(p.id));
    for (double v : {p.xyz.x(), p.xyz.y(), p.xyz.z()}) Append<double>(&out, v);
    Append<std::uint8_t>(&out, p.r);
    Append<std::uint8_t>(&out, p.g);
    Append<std::uint8_t>(&out, p.b);
    Append<double>(&out, p.error);
    Append<std::uint64_t>(&out, p.track.size());
    for (const ColmapTrackElement& t : p.track) {
      Append<std::uint32_t>(&out, t.image_id);
      Append<std::uint32_t>(&out, t.point2d_index);
    }
  }
  return out;
}

std::string Number(double value) { return FormatDouble(value); }

}  // namespace

const ColmapCamera* ColmapModel::FindCamera(std::uint32_t id) const {
  for (const ColmapCamera& c : cameras) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

const ColmapImage* ColmapModel::FindImage(std::uint32_t id) const {
  for (const ColmapImage& i : images) {
    if (i.id == id) return &i;
  }
  return nullptr;
}

int ColmapModelParamCount(const std::string& model) {
  for (const ModelInfo& m : kModels) {
    if (model == m.name) return m.params;
  }
  return -1;
}

std::string ColmapModelName(int model_id) {
  for (const ModelInfo& m : kModels) {
    if (model_id == m.id) return m.name;
  }
  return "";
}

bool IsColmapModel(const fs::path& folder) {
  std::error_code error;
  auto has = [&](const char* a, const char* b, const char* c) {
    return fs::is_regular_file(folder / a, error) && fs::is_regular_file(folder / b, error) &&
           fs::is_regular_file(folder / c, error);
  };
  return has("cameras.txt", "images.txt", "points3D.txt") ||
         has("cameras.bin", "images.bin", "points3D.bin");
}

namespace {

// Blank lines and comments, which COLMAP's text files may hold anywhere.
bool IsSkippedLine(std::string_view line) {
  return IsBlank(line) || SplitWhitespace(line)[0][0] == '#';
}

// One line of cameras.txt: 'CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]'.
ColmapCamera ParseCameraLine(std::string_view text, const std::string& cameras_file, int line) {
  const auto fields = SplitWhitespace(text);
  static const char* kFields[] = {"CAMERA_ID", "MODEL", "WIDTH", "HEIGHT", "PARAMS"};
  if (fields.size() < 5) {
    throw InputError(cameras_file, line, kFields[fields.size()],
                     "expected 'CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]'");
  }
  ColmapCamera camera;
  camera.id = static_cast<std::uint32_t>(
      ParseInteger(fields[0], cameras_file, line, "CAMERA_ID", 0, 0xffffffffLL));
  camera.model = std::string(fields[1]);
  camera.width = static_cast<int>(ParseInteger(fields[2], cameras_file, line, "WIDTH", 1, 65536));
  camera.height = static_cast<int>(ParseInteger(fields[3], cameras_file, line, "HEIGHT", 1, 65536));
  for (std::size_t k = 4; k < fields.size(); ++k) {
    camera.params.push_back(ParseFiniteDouble(fields[k], cameras_file, line, "PARAMS"));
  }
  return camera;
}

void ParseCamerasText(const std::string& cameras_text, const std::string& cameras_file,
                      ColmapModel* model) {
  const auto camera_lines = SplitLines(cameras_text);
  for (std::size_t i = 0; i < camera_lines.size(); ++i) {
    if (IsSkippedLine(camera_lines[i])) continue;
    const int line = static_cast<int>(i) + 1;
    const ColmapCamera camera = ParseCameraLine(camera_lines[i], cameras_file, line);
    CheckCamera(camera, cameras_file, line);
    if (model->FindCamera(camera.id)) {
      throw InputError(cameras_file, line, "CAMERA_ID",
                       "camera " + std::to_string(camera.id) + " appears twice");
    }
    model->cameras.push_back(camera);
  }
}

// The first line of an image in images.txt: 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME'.
ColmapImage ParseImageLine(std::string_view text, const std::string& images_file, int line) {
  const auto fields = SplitWhitespace(text);
  static const char* kFields[] = {"IMAGE_ID", "QW", "QX", "QY",        "QZ",
                                  "TX",       "TY", "TZ", "CAMERA_ID", "NAME"};
  if (fields.size() != 10) {
    throw InputError(images_file, line, fields.size() < 10 ? kFields[fields.size()] : "NAME",
                     "expected 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME' (10 values, a "
                     "name without blanks), found " +
                         std::to_string(fields.size()) + " values");
  }
  ColmapImage image;
  image.id = static_cast<std::uint32_t>(
      ParseInteger(fields[0], images_file, line, "IMAGE_ID", 0, 0xffffffffLL));
  double v[7];
  for (int k = 0; k < 7; ++k)
    v[k] = ParseFiniteDouble(fields[1 + k], images_file, line, kFields[1 + k]);
  image.cam_from_world =
      PoseFromValues(v[0], v[1], v[2], v[3], v[4], v[5], v[6], images_file, line);
  image.camera_id = static_cast<std::uint32_t>(
      ParseInteger(fields[8], images_file, line, "CAMERA_ID", 0, 0xffffffffLL));
  image.name = std::string(fields[9]);
  return image;
}

// The second line of an image in images.txt: triples 'X Y POINT3D_ID'.
void ParsePoints2DLine(std::string_view text, const std::string& images_file, int points_line,
                       ColmapImage* image) {
  const auto values = SplitWhitespace(text);
  if (values.size() % 3 != 0) {
    throw InputError(
        images_file, points_line, "POINTS2D",
        "expected triples 'X Y POINT3D_ID', found " + std::to_string(values.size()) + " values");
  }
  image->points2d.reserve(values.size() / 3);
  for (std::size_t k = 0; k < values.size(); k += 3) {
    ColmapPoint2D p;
    p.xy = Eigen::Vector2d(ParseFiniteDouble(values[k], images_file, points_line, "POINTS2D"),
                           ParseFiniteDouble(values[k + 1], images_file, points_line, "POINTS2D"));
    p.point3d_id =
        ParseInteger(values[k + 2], images_file, points_line, "POINTS2D", -1, 0x7fffffffffffffffLL);
    image->points2d.push_back(p);
  }
}

void ParseImagesText(const std::string& images_text, const std::string& images_file,
                     ColmapModel* model) {
  const auto image_lines = SplitLines(images_text);
  for (std::size_t i = 0; i < image_lines.size(); ++i) {
    if (IsSkippedLine(image_lines[i])) continue;
    const int line = static_cast<int>(i) + 1;
    ColmapImage image = ParseImageLine(image_lines[i], images_file, line);
    // The next line holds the 2D points (it may be empty), as COLMAP reads it.
    if (i + 1 < image_lines.size()) {
      ++i;
      const int points_line = static_cast<int>(i) + 1;
      ParsePoints2DLine(image_lines[i], images_file, points_line, &image);
    }
    model->images.push_back(std::move(image));
  }
}

// One line of points3D.txt: 'POINT3D_ID X Y Z R G B ERROR' and pairs 'IMAGE_ID POINT2D_IDX'.
ColmapPoint3D ParsePointLine(std::string_view text, const std::string& points_file, int line) {
  const auto fields = SplitWhitespace(text);
  static const char* kFields[] = {"POINT3D_ID", "X", "Y", "Z", "R", "G", "B", "ERROR"};
  if (fields.size() < 8 || (fields.size() - 8) % 2 != 0) {
    throw InputError(points_file, line, fields.size() < 8 ? kFields[fields.size()] : "TRACK",
                     "expected 'POINT3D_ID X Y Z R G B ERROR' and pairs 'IMAGE_ID "
                     "POINT2D_IDX', found " +
                         std::to_string(fields.size()) + " values");
  }
  ColmapPoint3D p;
  p.id = ParseInteger(fields[0], points_file, line, "POINT3D_ID", 0, 0x7fffffffffffffffLL);
  p.xyz = Eigen::Vector3d(ParseFiniteDouble(fields[1], points_file, line, "X"),
                          ParseFiniteDouble(fields[2], points_file, line, "Y"),
                          ParseFiniteDouble(fields[3], points_file, line, "Z"));
  p.r = static_cast<std::uint8_t>(ParseInteger(fields[4], points_file, line, "R", 0, 255));
  p.g = static_cast<std::uint8_t>(ParseInteger(fields[5], points_file, line, "G", 0, 255));
  p.b = static_cast<std::uint8_t>(ParseInteger(fields[6], points_file, line, "B", 0, 255));
  p.error = ParseFiniteDouble(fields[7], points_file, line, "ERROR");
  for (std::size_t k = 8; k < fields.size(); k += 2) {
    ColmapTrackElement t;
    t.image_id = static_cast<std::uint32_t>(
        ParseInteger(fields[k], points_file, line, "TRACK", 0, 0xffffffffLL));
    t.point2d_index = static_cast<std::uint32_t>(
        ParseInteger(fields[k + 1], points_file, line, "TRACK", 0, 0xffffffffLL));
    p.track.push_back(t);
  }
  return p;
}

void ParsePointsText(const std::string& points_text, const std::string& points_file,
                     ColmapModel* model) {
  const auto point_lines = SplitLines(points_text);
  for (std::size_t i = 0; i < point_lines.size(); ++i) {
    if (IsSkippedLine(point_lines[i])) continue;
    const int line = static_cast<int>(i) + 1;
    model->points.push_back(ParsePointLine(point_lines[i], points_file, line));
  }
}

// One camera record of cameras.bin.
ColmapCamera ReadCameraBinary(BinaryReader& in) {
  ColmapCamera camera;
  camera.id = in.Read<std::uint32_t>("camera_id");
  const std::int32_t model_id = in.Read<std::int32_t>("model_id");
  camera.model = ColmapModelName(model_id);
  if (camera.model.empty()) {
    throw InputError(in.file(), 0, "MODEL",
                     "camera " + std::to_string(camera.id) + ": model number " +
                         std::to_string(model_id) + " is not a COLMAP camera model");
  }
  const std::uint64_t width = in.Read<std::uint64_t>("width");
  const std::uint64_t height = in.Read<std::uint64_t>("height");
  if (width < 1 || width > 65536 || height < 1 || height > 65536) {
    throw InputError(in.file(), 0, "WIDTH",
                     "camera " + std::to_string(camera.id) + ": size " + std::to_string(width) +
                         "x" + std::to_string(height) + " is outside 1..65536");
  }
  camera.width = static_cast<int>(width);
  camera.height = static_cast<int>(height);
  const int params = ColmapModelParamCount(camera.model);
  for (int k = 0; k < params; ++k) camera.params.push_back(in.ReadFinite("PARAMS"));
  return camera;
}

void ReadCamerasBinary(const std::string& cameras_bytes, const fs::path& folder,
                       ColmapModel* model) {
  BinaryReader in(cameras_bytes, (folder / "cameras.bin").string());
  const std::size_t count = in.ReadCount("num_cameras", 24);
  model->cameras.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const ColmapCamera camera = ReadCameraBinary(in);
    if (model->FindCamera(camera.id)) {
      throw InputError(in.file(), 0, "CAMERA_ID",
                       "camera " + std::to_string(camera.id) + " appears twice");
    }
    model->cameras.push_back(camera);
  }
  if (!in.AtEnd()) throw InputError(in.file(), 0, "", "bytes after the last camera");
}

// One image record of images.bin, with its 2D points.
ColmapImage ReadImageBinary(BinaryReader& in) {
  ColmapImage image;
  image.id = in.Read<std::uint32_t>("IMAGE_ID");
  double v[7];
  for (double& x : v) x = in.ReadFinite("QW");
  image.cam_from_world = PoseFromValues(v[0], v[1], v[2], v[3], v[4], v[5], v[6], in.file(), 0);
  image.camera_id = in.Read<std::uint32_t>("CAMERA_ID");
  image.name = in.ReadString("NAME");
  const std::size_t points = in.ReadCount("POINTS2D", 24);
  image.points2d.reserve(points);
  for (std::size_t k = 0; k < points; ++k) {
    ColmapPoint2D p;
    const double x = in.ReadFinite("POINTS2D");
    const double y = in.ReadFinite("POINTS2D");
    p.xy = Eigen::Vector2d(x, y);
    p.point3d_id = in.Read<std::int64_t>("POINTS2D");
    if (p.point3d_id < -1) p.point3d_id = -1;
    image.points2d.push_back(p);
  }
  return image;
}

void ReadImagesBinary(const std::string& images_bytes, const fs::path& folder, ColmapModel* model) {
  BinaryReader in(images_bytes, (folder / "images.bin").string());
  const std::size_t count = in.ReadCount("num_reg_images", 73);
  model->images.reserve(count);
  for (std::size_t i = 0; i < count; ++i) model->images.push_back(ReadImageBinary(in));
  if (!in.AtEnd()) throw InputError(in.file(), 0, "", "bytes after the last image");
}

// One point record of points3D.bin, with its track.
ColmapPoint3D ReadPointBinary(BinaryReader& in) {
  ColmapPoint3D p;
  const std::uint64_t id = in.Read<std::uint64_t>("POINT3D_ID");
  if (id > 0x7fffffffffffffffULL) {
    throw InputError(in.file(), 0, "POINT3D_ID", "point id " + std::to_string(id) + " too large");
  }
  p.id = static_cast<std::int64_t>(id);
  const double x = in.ReadFinite("X");
  const double y = in.ReadFinite("Y");
  const double z = in.ReadFinite("Z");
  p.xyz = Eigen::Vector3d(x, y, z);
  p.r = in.Read<std::uint8_t>("R");
  p.g = in.Read<std::uint8_t>("G");
  p.b = in.Read<std::uint8_t>("B");
  p.error = in.Read<double>("ERROR");
  const std::size_t track = in.ReadCount("TRACK", 8);
  p.track.reserve(track);
  for (std::size_t k = 0; k < track; ++k) {
    ColmapTrackElement t;
    t.image_id = in.Read<std::uint32_t>("TRACK");
    t.point2d_index = in.Read<std::uint32_t>("TRACK");
    p.track.push_back(t);
  }
  return p;
}

void ReadPointsBinary(const std::string& points_bytes, const fs::path& folder, ColmapModel* model) {
  BinaryReader in(points_bytes, (folder / "points3D.bin").string());
  const std::size_t count = in.ReadCount("num_points3D", 51);
  model->points.reserve(count);
  for (std::size_t i = 0; i < count; ++i) model->points.push_back(ReadPointBinary(in));
  if (!in.AtEnd()) throw InputError(in.file(), 0, "", "bytes after the last point");
}

}  // namespace

ColmapModel ParseColmapText(const std::string& cameras_text, const std::string& images_text,
                            const std::string& points_text, const fs::path& folder) {
  ColmapModel model;
  const std::string cameras_file = (folder / "cameras.txt").string();
  const std::string images_file = (folder / "images.txt").string();
  const std::string points_file = (folder / "points3D.txt").string();
  ParseCamerasText(cameras_text, cameras_file, &model);
  ParseImagesText(images_text, images_file, &model);
  ParsePointsText(points_text, points_file, &model);
  CheckReferences(&model, images_file, points_file);
  return model;
}

ColmapModel ParseColmapBinary(const std::string& cameras_bytes, const std::string& images_bytes,
                              const std::string& points_bytes, const fs::path& folder) {
  ColmapModel model;
  ReadCamerasBinary(cameras_bytes, folder, &model);
  ReadImagesBinary(images_bytes, folder, &model);
  ReadPointsBinary(points_bytes, folder, &model);
  CheckReferences(&model, (folder / "images.bin").string(), (folder / "points3D.bin").string());
  return model;
}

ColmapModel ReadColmapModel(const fs::path& folder) {
  std::error_code error;
  if (fs::is_regular_file(folder / "cameras.txt", error)) {
    const std::string cameras = ReadFileToString(folder / "cameras.txt");
    const std::string images = ReadFileToString(folder / "images.txt");
    const std::string points = ReadFileToString(folder / "points3D.txt");
    return NameInputOnBadAlloc(folder.string(),
                               [&] { return ParseColmapText(cameras, images, points, folder); });
  }
  if (fs::is_regular_file(folder / "cameras.bin", error)) {
    const std::string cameras = ReadFileToString(folder / "cameras.bin");
    const std::string images = ReadFileToString(folder / "images.bin");
    const std::string points = ReadFileToString(folder / "points3D.bin");
    return NameInputOnBadAlloc(folder.string(),
                               [&] { return ParseColmapBinary(cameras, images, points, folder); });
  }
  throw InputError(folder.string(), 0, "",
                   "is not a COLMAP model (no cameras.txt, images.txt, points3D.txt or the .bin "
                   "files)");
}

std::string FormatColmapCamerasText(const ColmapModel& model) {
  std::string text =
      "# Camera list with one line of data per camera:\n"
      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      "# Number of cameras: " +
      std::to_string(model.cameras.size()) + "\n";
  for (const ColmapCamera& c : model.cameras) {
    text += std::to_string(c.id) + " " + c.model + " " + std::to_string(c.width) + " " +
            std::to_string(c.height);
    for (double p : c.params) text += " " + Number(p);
    text += "\n";
  }
  return text;
}

std::string FormatColmapImagesText(const ColmapModel& model) {
  std::size_t observations = 0;
  for (const ColmapImage& image : model.images) observations += image.points2d.size();
  std::string text =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "# Number of images: " +
      std::to_string(model.images.size()) + ", mean observations per image: " +
      Number(model.images.empty() ? 0.0 : static_cast<double>(observations) / model.images.size()) +
      "\n";
  for (const ColmapImage& image : model.images) {
    const Eigen::Quaterniond& q = image.cam_from_world.rotation;
    const Eigen::Vector3d& t = image.cam_from_world.translation;
    text += std::to_string(image.id) + " " + Number(q.w()) + " " + Number(q.x()) + " " +
            Number(q.y()) + " " + Number(q.z()) + " " + Number(t.x()) + " " + Number(t.y()) + " " +
            Number(t.z()) + " " + std::to_string(image.camera_id) + " " + image.name + "\n";
    std::string points;
    for (const ColmapPoint2D& p : image.points2d) {
      if (!points.empty()) points += ' ';
      points += Number(p.xy.x()) + " " + Number(p.xy.y()) + " " + std::to_string(p.point3d_id);
    }
    text += points + "\n";
  }
  return text;
}

std::string FormatColmapPointsText(const ColmapModel& model) {
  std::size_t length = 0;
  for (const ColmapPoint3D& p : model.points) length += p.track.size();
  std::string text =
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      "# Number of points: " +
      std::to_string(model.points.size()) + ", mean track length: " +
      Number(model.points.empty() ? 0.0 : static_cast<double>(length) / model.points.size()) + "\n";
  for (const ColmapPoint3D& p : model.points) {
    text += std::to_string(p.id) + " " + Number(p.xyz.x()) + " " + Number(p.xyz.y()) + " " +
            Number(p.xyz.z()) + " " + std::to_string(p.r) + " " + std::to_string(p.g) + " " +
            std::to_string(p.b) + " " + Number(p.error);
    for (const ColmapTrackElement& t : p.track) {
      text += " " + std::to_string(t.image_id) + " " + std::to_string(t.point2d_index);
    }
    text += "\n";
  }
  return text;
}

void WriteColmapModel(const ColmapModel& model, const fs::path& folder, bool binary) {
  AtomicDirectory out(folder);
  if (binary) {
    WriteFileAtomically(out.staging() / "cameras.bin", FormatCamerasBinary(model));
    WriteFileAtomically(out.staging() / "images.bin", FormatImagesBinary(model));
    WriteFileAtomically(out.staging() / "points3D.bin", FormatPointsBinary(model));
  } else {
    WriteFileAtomically(out.staging() / "cameras.txt", FormatColmapCamerasText(model));
    WriteFileAtomically(out.staging() / "images.txt", FormatColmapImagesText(model));
    WriteFileAtomically(out.staging() / "points3D.txt", FormatColmapPointsText(model));
  }
  out.Commit();
}

Camera ColmapCameraToCamera(const ColmapCamera& c, const std::string& file) {
  const std::vector<double>& p = c.params;
  const std::string where = "camera " + std::to_string(c.id) + ": ";
  if (ColmapModelParamCount(c.model) != static_cast<int>(p.size())) {
    throw InputError(file, 0, "PARAMS", where + "wrong parameter count for " + c.model);
  }
  double fx = 0, fy = 0, cx = 0, cy = 0, k1 = 0, k2 = 0, p1 = 0, p2 = 0;
  if (c.model == "SIMPLE_PINHOLE") {
    fx = fy = p[0], cx = p[1], cy = p[2];
  } else if (c.model == "PINHOLE") {
    fx = p[0], fy = p[1], cx = p[2], cy = p[3];
  } else if (c.model == "SIMPLE_RADIAL") {
    fx = fy = p[0], cx = p[1], cy = p[2], k1 = p[3];
  } else if (c.model == "RADIAL") {
    fx = fy = p[0], cx = p[1], cy = p[2], k1 = p[3], k2 = p[4];
  } else if (c.model == "OPENCV") {
    fx = p[0], fy = p[1], cx = p[2], cy = p[3], k1 = p[4], k2 = p[5], p1 = p[6], p2 = p[7];
  } else {
    throw InputError(file, 0, "MODEL",
                     where + c.model +
                         " cannot be represented by this program's camera (pinhole with k1, k2, "
                         "p1, p2); supported: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, "
                         "OPENCV (undistort the images with colmap image_undistorter)");
  }
  if (!(fx > 0) || !(fy > 0))
    throw InputError(file, 0, "PARAMS", where + "focal length must be positive");
  const Eigen::Vector2d centre = PixelFromColmap(Eigen::Vector2d(cx, cy));
  Camera camera = Camera::Pinhole(c.width, c.height, fx, fy, centre.x(), centre.y());
  if (k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0) camera = camera.WithDistortion(k1, k2, p1, p2);
  return camera;
}

ColmapCamera CameraToColmapCamera(const Camera& camera, std::uint32_t id) {
  if (camera.model() != CameraModel::kPinhole) {
    throw InputError(
        "COLMAP has no equirectangular camera model: only pinhole maps can be "
        "exported to COLMAP (camera " +
        camera.ToString() + ")");
  }
  ColmapCamera c;
  c.id = id;
  c.width = camera.width();
  c.height = camera.height();
  const Eigen::Vector2d centre = PixelToColmap(Eigen::Vector2d(camera.cx(), camera.cy()));
  if (camera.HasDistortion()) {
    c.model = "OPENCV";
    c.params = {camera.fx(), camera.fy(), centre.x(),  centre.y(),
                camera.k1(), camera.k2(), camera.p1(), camera.p2()};
  } else {
    c.model = "PINHOLE";
    c.params = {camera.fx(), camera.fy(), centre.x(), centre.y()};
  }
  return c;
}

}  // namespace viewseq
