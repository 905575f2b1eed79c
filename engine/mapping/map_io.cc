#include "engine/mapping/map_io.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/camera_json.h"
#include "engine/io/json_util.h"
#include "engine/io/ply_io.h"
#include "engine/io/trajectory_io.h"

namespace viewseq {
namespace {

constexpr int kMapFormatVersion = 1;
constexpr const char* kPlyHeaderStart =
    "ply\nformat binary_little_endian 1.0\ncomment viewseq map points\n";

nlohmann::json PoseToJson(const Rigid3d& pose) {
  return {{"qw", pose.rotation.w()},   {"qx", pose.rotation.x()},    {"qy", pose.rotation.y()},
          {"qz", pose.rotation.z()},   {"tx", pose.translation.x()}, {"ty", pose.translation.y()},
          {"tz", pose.translation.z()}};
}

Rigid3d PoseFromJson(const JsonView& view) {
  // Members are set directly: the constructor would renormalise and change the last bits.
  Rigid3d pose;
  pose.rotation = Eigen::Quaterniond(view.Double("qw"), view.Double("qx"), view.Double("qy"),
                                     view.Double("qz"));
  pose.translation = Eigen::Vector3d(view.Double("tx"), view.Double("ty"), view.Double("tz"));
  const double norm = pose.rotation.norm();
  if (std::abs(norm - 1.0) > 1e-6) view.Fail("qw", "quaternion is not of unit length");
  return pose;
}

template <typename T>
void Append(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out->append(bytes, sizeof(T));
}

// Points with double coordinates so that a saved map loads back bit for bit; CloudCompare and
// MeshLab read double PLY properties.
std::string FormatPointsPly(const std::vector<MapPoint>& points) {
  std::string out = kPlyHeaderStart;
  out += "element vertex " + std::to_string(points.size()) + "\n";
  out +=
      "property double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property int observations\nend_header\n";
  out.reserve(out.size() + points.size() * 31);
  for (const MapPoint& p : points) {
    Append(&out, p.point_in_world.x());
    Append(&out, p.point_in_world.y());
    Append(&out, p.point_in_world.z());
    Append(&out, p.r);
    Append(&out, p.g);
    Append(&out, p.b);
    Append(&out, static_cast<std::int32_t>(p.observations));
  }
  return out;
}

std::vector<MapPoint> ReadPointsPly(const std::filesystem::path& path) {
  const std::string bytes = ReadFileToString(path);
  const std::string end_marker = "end_header\n";
  const std::size_t header_end = bytes.find(end_marker);
  if (bytes.rfind(kPlyHeaderStart, 0) == 0 && header_end != std::string::npos) {
    std::istringstream header(bytes.substr(0, header_end));
    std::string line;
    std::size_t count = 0;
    bool found = false;
    while (std::getline(header, line)) {
      if (line.rfind("element vertex ", 0) == 0) {
        count = std::stoull(line.substr(15));
        found = true;
      }
    }
    const std::size_t body = header_end + end_marker.size();
    constexpr std::size_t kStride = 3 * sizeof(double) + 3 + sizeof(std::int32_t);
    if (!found || bytes.size() < body + count * kStride) {
      throw InputError(path.string(), 0, "vertex", "body shorter than the declared vertex count");
    }
    std::vector<MapPoint> points(count);
    const char* data = bytes.data() + body;
    for (std::size_t i = 0; i < count; ++i, data += kStride) {
      double xyz[3];
      std::memcpy(xyz, data, sizeof(xyz));
      MapPoint& p = points[i];
      p.point_in_world = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
      if (!p.point_in_world.allFinite()) {
        throw InputError(path.string(), 0, "vertex " + std::to_string(i), "not finite");
      }
      p.r = static_cast<std::uint8_t>(data[24]);
      p.g = static_cast<std::uint8_t>(data[25]);
      p.b = static_cast<std::uint8_t>(data[26]);
      std::int32_t observations = 0;
      std::memcpy(&observations, data + 27, sizeof(observations));
      p.observations = observations;
    }
    return points;
  }
  // Any other PLY (edited in a point-cloud tool): positions and colours only.
  const PointCloud cloud = ReadPly(path);
  std::vector<MapPoint> points(cloud.positions.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].point_in_world = cloud.positions[i];
    if (cloud.HasColors()) {
      points[i].r = cloud.colors[i].r;
      points[i].g = cloud.colors[i].g;
      points[i].b = cloud.colors[i].b;
    }
  }
  return points;
}

std::string ImagePathForJson(const std::filesystem::path& image,
                             const std::filesystem::path& root) {
  if (!root.empty() && image.is_absolute()) {
    const std::filesystem::path relative = image.lexically_relative(root);
    if (!relative.empty() && *relative.begin() != "..") return relative.generic_string();
  }
  return image.string();
}

}  // namespace

std::string ProvenanceId(const nlohmann::json& provenance) {
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : provenance.dump()) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  static const char* kHex = "0123456789abcdef";
  std::string id(16, '0');
  for (int i = 15; i >= 0; --i, hash >>= 4) id[static_cast<std::size_t>(i)] = kHex[hash & 15];
  return id;
}

void SaveMap(const Map& map, const std::filesystem::path& dir) {
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
    if (!map.keyframes[i].world_from_cam.IsFinite()) {
      throw ComputationError("map: keyframe " + std::to_string(map.keyframes[i].id) +
                             " has a non-finite pose; not saved");
    }
  }
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    if (!map.points[i].point_in_world.allFinite()) {
      throw ComputationError("map: point " + std::to_string(i) + " is not finite; not saved");
    }
  }
  AtomicDirectory out(dir);
  WriteFileAtomically(out.staging() / "points.ply", FormatPointsPly(map.points));
  Trajectory trajectory;
  for (const Keyframe& keyframe : map.keyframes) {
    trajectory.push_back({keyframe.timestamp, keyframe.world_from_cam});
  }
  WriteTumTrajectory(out.staging() / "trajectory.tum", trajectory);

  nlohmann::json j;
  j["format"] = "viewseq-map";
  j["version"] = kMapFormatVersion;
  j["id"] = map.id;
  j["bucket_size_m"] = map.bucket_size_m;
  j["dataset_root"] = map.dataset_root.string();
  const Camera camera = map.keyframes.empty() ? Camera() : map.keyframes.front().camera;
  j["camera"] = CameraToJson(camera);
  nlohmann::json keyframes = nlohmann::json::array();
  for (const Keyframe& keyframe : map.keyframes) {
    nlohmann::json k = {{"id", keyframe.id},
                        {"timestamp", keyframe.timestamp},
                        {"image", ImagePathForJson(keyframe.image_path, map.dataset_root)},
                        {"world_from_cam", PoseToJson(keyframe.world_from_cam)}};
    if (!(keyframe.camera == camera)) k["camera"] = CameraToJson(keyframe.camera);
    keyframes.push_back(k);
  }
  j["keyframes"] = keyframes;
  j["points"] = {{"file", "points.ply"}, {"count", map.points.size()}};
  j["provenance"] = map.provenance;
  WriteJsonFileAtomically(out.staging() / "map.json", j);
  WriteJsonFileAtomically(out.staging() / "report.json",
                          map.report.is_null() ? nlohmann::json::object() : map.report);
  out.Commit();
}

Map LoadMap(const std::filesystem::path& dir) {
  const std::filesystem::path json_path = dir / "map.json";
  if (!std::filesystem::exists(json_path)) {
    throw InputError(json_path.string(), 0, "", "missing: not a map folder");
  }
  const nlohmann::json root = ReadJsonFile(json_path);
  const JsonView view(root, json_path.string());
  if (view.String("format") != "viewseq-map") view.Fail("format", "must be 'viewseq-map'");
  const int version = view.Int("version");
  if (version != kMapFormatVersion) {
    view.Fail("version", "is " + std::to_string(version) + ", this program reads version " +
                             std::to_string(kMapFormatVersion));
  }
  Map map;
  map.id = view.StringOr("id", "");
  map.bucket_size_m = view.Double("bucket_size_m");
  if (!(map.bucket_size_m > 0)) view.Fail("bucket_size_m", "must be positive");
  map.dataset_root = view.StringOr("dataset_root", "");
  const Camera camera = CameraFromJson(view.Object("camera"));
  const JsonView keyframes = view.Array("keyframes");
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const JsonView k = keyframes.At(i);
    Keyframe keyframe;
    keyframe.id = k.Int("id");
    keyframe.timestamp = k.Double("timestamp");
    std::filesystem::path image = k.String("image");
    keyframe.image_path =
        image.is_absolute() || map.dataset_root.empty() ? image : map.dataset_root / image;
    keyframe.world_from_cam = PoseFromJson(k.Object("world_from_cam"));
    keyframe.camera = k.Has("camera") ? CameraFromJson(k.Object("camera")) : camera;
    map.keyframes.push_back(keyframe);
  }
  const JsonView points = view.Object("points");
  const std::string file = points.StringOr("file", "points.ply");
  const int count = points.Int("count");
  map.points = ReadPointsPly(dir / file);
  if (static_cast<int>(map.points.size()) != count) {
    points.Fail("count", "is " + std::to_string(count) + " but " + file + " holds " +
                             std::to_string(map.points.size()) + " points");
  }
  if (root.contains("provenance")) map.provenance = root["provenance"];
  const std::filesystem::path report_path = dir / "report.json";
  if (std::filesystem::exists(report_path)) map.report = ReadJsonFile(report_path);
  return map;
}

}  // namespace viewseq
