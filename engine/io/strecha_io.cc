#include "engine/io/strecha_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_size.h"
#include "engine/io/text_fields.h"

namespace viewseq {
namespace fs = std::filesystem;

namespace {

struct StrechaLine {
  int number;
  std::vector<std::string_view> values;
};

// The nine non-blank lines in order: K (3), distortion (1), R (3), t (1), size (1).
std::vector<StrechaLine> StrechaLines(const std::string& text, const std::string& file_name) {
  std::vector<StrechaLine> lines;
  const auto raw = SplitLines(text);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (IsBlank(raw[i])) continue;
    lines.push_back({static_cast<int>(i) + 1, SplitWhitespace(raw[i])});
  }
  static const char* kFieldOfLine[] = {"K", "K", "K", "distortion", "R", "R", "R", "t", "size"};
  if (lines.size() < 9) {
    throw InputError(
        file_name, static_cast<int>(raw.size()) + 1, kFieldOfLine[lines.size()],
        "expected 9 lines (K, distortion, R, t, size), found " + std::to_string(lines.size()));
  }
  if (lines.size() > 9) {
    throw InputError(file_name, lines[9].number, "size", "unexpected line after the image size");
  }
  return lines;
}

}  // namespace

StrechaCamera ParseStrechaCamera(const std::string& text, const std::string& file_name) {
  const std::vector<StrechaLine> lines = StrechaLines(text, file_name);
  auto numbers = [&](int index, std::size_t count, const std::string& field) {
    const StrechaLine& line = lines[index];
    if (line.values.size() != count) {
      throw InputError(file_name, line.number, field,
                       "expected " + std::to_string(count) + " values, found " +
                           std::to_string(line.values.size()));
    }
    std::vector<double> result;
    for (std::string_view v : line.values) {
      result.push_back(ParseFiniteDouble(v, file_name, line.number, field));
    }
    return result;
  };
  Eigen::Matrix3d K, R;
  for (int row = 0; row < 3; ++row) {
    const auto k = numbers(row, 3, "K");
    const auto r = numbers(4 + row, 3, "R");
    for (int col = 0; col < 3; ++col) {
      K(row, col) = k[col];
      R(row, col) = r[col];
    }
  }
  const auto distortion = numbers(3, 3, "distortion");
  const auto t = numbers(7, 3, "t");
  const StrechaLine& size_line = lines[8];
  if (size_line.values.size() != 2) {
    throw InputError(file_name, size_line.number, "size", "expected 'WIDTH HEIGHT'");
  }
  const int width = static_cast<int>(
      ParseInteger(size_line.values[0], file_name, size_line.number, "size", 1, 65536));
  const int height = static_cast<int>(
      ParseInteger(size_line.values[1], file_name, size_line.number, "size", 1, 65536));

  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || std::abs(K(2, 2) - 1) > 1e-9) {
    throw InputError(file_name, lines[1].number, "K", "last rows must be '0 fy cy' and '0 0 1'");
  }
  if (K(0, 0) <= 0 || K(1, 1) <= 0) {
    throw InputError(file_name, lines[0].number, "K", "focal lengths must be positive");
  }
  if (std::abs(K(0, 1)) > 1e-9 * K(0, 0)) {
    throw InputError(file_name, lines[0].number, "K", "non-zero skew is not supported");
  }
  if (std::any_of(distortion.begin(), distortion.end(), [](double d) { return d != 0; })) {
    throw InputError(file_name, lines[3].number, "distortion",
                     "non-zero radial distortion is not supported (undistort the images)");
  }
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-3 || R.determinant() < 0) {
    throw InputError(file_name, lines[4].number, "R",
                     "is not a rotation (|R^T R - I| = " + FormatDouble(orthogonality) +
                         ", det = " + FormatDouble(R.determinant()) + ")");
  }
  // Re-orthonormalise the 6-digit rotation so that downstream code sees an exact rotation.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();

  StrechaCamera camera;
  camera.camera = Camera::Pinhole(width, height, K(0, 0), K(1, 1), K(0, 2), K(1, 2));
  camera.world_from_cam = Rigid3d(rotation, Eigen::Vector3d(t[0], t[1], t[2]));
  return camera;
}

StrechaCamera ReadStrechaCamera(const fs::path& path) {
  return ParseStrechaCamera(ReadFileToString(path), path.string());
}

std::string FormatStrechaCamera(const StrechaCamera& camera) {
  const Camera& c = camera.camera;
  const Eigen::Matrix3d R = camera.world_from_cam.RotationMatrix();
  const Eigen::Vector3d& t = camera.world_from_cam.translation;
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer,
                "%.17g 0 %.17g\n0 %.17g %.17g\n0 0 1\n0 0 0\n"
                "%.17g %.17g %.17g\n%.17g %.17g %.17g\n%.17g %.17g %.17g\n"
                "%.17g %.17g %.17g\n%d %d\n",
                c.fx(), c.cx(), c.fy(), c.cy(), R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                R(1, 2), R(2, 0), R(2, 1), R(2, 2), t.x(), t.y(), t.z(), c.width(), c.height());
  return buffer;
}

void WriteStrechaCamera(const fs::path& path, const StrechaCamera& camera) {
  WriteFileAtomically(path, FormatStrechaCamera(camera));
}

bool IsStrechaScene(const fs::path& folder) {
  std::error_code error;
  return fs::is_directory(folder / "cameras", error) && fs::is_directory(folder / "images", error);
}

Dataset ReadStrechaScene(const fs::path& folder) {
  const fs::path root = fs::absolute(folder).lexically_normal();
  if (!IsStrechaScene(root)) {
    throw InputError(root.string(), 0, "", "not a Strecha scene (needs cameras/ and images/)");
  }
  std::vector<fs::path> images;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(root / "images", error)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (entry.is_regular_file() && (extension == ".jpg" || extension == ".png")) {
      images.push_back(entry.path());
    }
  }
  if (error) throw IoError("cannot list '" + (root / "images").string() + "': " + error.message());
  if (images.empty())
    throw InputError((root / "images").string(), 0, "", "has no .jpg or .png images");
  std::sort(images.begin(), images.end());

  Dataset dataset;
  dataset.root = root;
  dataset.name = root.filename().string();
  for (std::size_t i = 0; i < images.size(); ++i) {
    const fs::path camera_file = root / "cameras" / (images[i].filename().string() + ".camera");
    if (!fs::exists(camera_file, error)) {
      throw InputError(camera_file.string(), 0, "",
                       "missing camera file for image '" + images[i].filename().string() + "'");
    }
    const StrechaCamera camera = ReadStrechaCamera(camera_file);
    // The camera file's image size must be the image's: a calibration of another
    // resolution would give wrong rays without a word.
    if (const auto size = ReadImageSize(images[i])) {
      if (size->width != camera.camera.width() || size->height != camera.camera.height()) {
        throw InputError(camera_file.string(), 0, "size",
                         "the camera is " + std::to_string(camera.camera.width()) + "x" +
                             std::to_string(camera.camera.height()) + " but its image '" +
                             images[i].filename().string() + "' is " + std::to_string(size->width) +
                             "x" + std::to_string(size->height));
      }
    }
    DatasetFrame frame;
    frame.index = static_cast<int>(i);
    frame.timestamp = static_cast<double>(i);
    frame.image_path = images[i];
    frame.world_from_cam_truth = camera.world_from_cam;
    dataset.frames.push_back(frame);
    dataset.per_frame_cameras.push_back(camera.camera);
  }
  dataset.camera = dataset.per_frame_cameras.front();
  return dataset;
}

}  // namespace viewseq
