#include "engine/package/route_package.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>
#include <sstream>

#include "engine/core/error.h"
#include "engine/package/package_signature.h"
#include "engine/package/sha256.h"
#include "engine/package/zip_archive.h"

namespace viewseq {
namespace {

using nlohmann::json;

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

int LineOfOffset(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
}

[[noreturn]] void FailPackage(const std::string& source, const std::string& field,
                              const std::string& problem) {
  throw InputError(source, 0, field, problem);
}

// The manifest on its own: format, version, camera, a window grid that tiles the camera's
// image, feature scaling, and the location SVMs' input size.
void CheckManifestShape(const RoutePackageManifest& m, const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    FailPackage(source, field, problem);
  };
  if (m.format_name != kRoutePackageFormatName) fail("format", "is not " + m.format_name);
  if (m.version_major != kRoutePackageVersionMajor) fail("version", "unsupported major version");
  if (m.locations.empty()) fail("locations", "a package needs at least one location");
  if (m.camera.width() <= 0 || m.camera.height() <= 0) fail("camera", "has no size");
  const PackageWindowGrid& g = m.window_grid;
  if (g.cols <= 0 || g.rows <= 0 || g.window_width_px <= 0 || g.window_height_px <= 0) {
    fail("window_grid", "needs positive cols, rows and window sizes");
  }
  if (g.image_width != m.camera.width() || g.image_height != m.camera.height()) {
    fail("window_grid", "image size " + std::to_string(g.image_width) + "x" +
                            std::to_string(g.image_height) + " differs from the camera's " +
                            std::to_string(m.camera.width()) + "x" +
                            std::to_string(m.camera.height()));
  }
  if (g.window_width_px > g.image_width || g.window_height_px > g.image_height) {
    fail("window_grid", "windows are larger than the image");
  }
  if (m.object_classes.empty()) fail("object_classes", "is empty");
  const PackageFeatureScaling& s = m.feature_scaling;
  if (s.lower.size() != s.upper.size() || s.lower.size() != s.feature_names.size()) {
    fail("feature_scaling", "names, lower and upper bounds differ in length");
  }
  if (s.lower.empty()) fail("feature_scaling.features", "is empty");
  if (g.cols != g.image_width / g.window_width_px ||
      g.rows != g.image_height / g.window_height_px) {
    fail("window_grid", std::to_string(g.cols) + " x " + std::to_string(g.rows) +
                            " windows do not tile the image with windows of " +
                            std::to_string(g.window_width_px) + " x " +
                            std::to_string(g.window_height_px) + " px");
  }
  // A location SVM reads one value per window and object class (a one-hot label or the class
  // probabilities), for every class of this reader.
  const int expected_dim = g.CellCount() * kObjectClassCount;
  if (m.location_feature_dim != expected_dim) {
    fail("location_feature_dim", "is " + std::to_string(m.location_feature_dim) +
                                     " but the grid's " + std::to_string(g.CellCount()) +
                                     " windows x " + std::to_string(kObjectClassCount) +
                                     " classes make " + std::to_string(expected_dim));
  }
}

// Safe entry names, and every file the manifest refers to, so that a missing one is named as
// what it is (the object model, a location's view or model); no two locations share a model.
void CheckReferencedFiles(const RoutePackageContents& contents, const std::string& source) {
  const RoutePackageManifest& m = contents.manifest;
  for (const auto& [name, data] : contents.files) {
    CheckArchiveEntryName(source, name);
    if (name == kRoutePackageManifestName) {
      FailPackage(source, name, "files must not hold the manifest");
    }
  }
  auto require = [&](const std::string& name, const std::string& what) {
    if (!contents.files.count(name)) {
      FailPackage(source, name, what + " '" + name + "' is missing from the package");
    }
  };
  require(m.object_model_file, "object model");
  std::set<std::string> model_names;
  for (const PackageLocation& l : m.locations) {
    const std::string who = "location " + std::to_string(l.id) + " (" + l.name + ")";
    if (l.view_files.empty()) {
      FailPackage(source, "locations[" + std::to_string(l.id) + "].views", who + " has no views");
    }
    for (const std::string& view : l.view_files) require(view, who + ": view");
    if (!model_names.insert(l.model_file).second) {
      FailPackage(source, l.model_file, who + " shares its model file with another location");
    }
    require(l.model_file, who + ": model");
  }
}

// Integrity: nothing changed, nothing added since export (when the manifest lists checksums).
void CheckChecksums(const RoutePackageContents& contents, const std::string& source) {
  const RoutePackageManifest& m = contents.manifest;
  if (m.checksums.empty()) return;
  for (const auto& [name, sha] : m.checksums) {
    auto it = contents.files.find(name);
    if (it == contents.files.end()) {
      FailPackage(source, name, "listed in manifest.json files but missing from the package");
    }
    if (Sha256Hex(it->second) != sha) {
      FailPackage(source, name,
                  "SHA-256 checksum mismatch: the file was modified or corrupted after export");
    }
  }
  for (const auto& [name, data] : contents.files) {
    if (!m.checksums.count(name)) {
      FailPackage(source, name, "entry is not listed in manifest.json files (added after export?)");
    }
  }
}

// The models against the manifest: the recogniser's classes must be the manifest's and its
// features the scaled ones; location models are binary and read location_feature_dim values.
void CheckModelsAgainstManifest(const RoutePackageContents& contents, const std::string& source) {
  const RoutePackageManifest& m = contents.manifest;
  const LibsvmModelInfo objects = InspectLibsvmModel(contents.files.at(m.object_model_file),
                                                     source + ":" + m.object_model_file);
  std::set<int> class_ids;
  for (ObjectClass c : m.object_classes) class_ids.insert(static_cast<int>(c));
  for (int label : objects.labels) {
    if (!class_ids.count(label)) {
      FailPackage(source, m.object_model_file,
                  "object model has label " + std::to_string(label) +
                      ", which is not among the manifest's object classes");
    }
  }
  const std::size_t scaled = m.feature_scaling.lower.size();
  if (objects.max_feature_index > static_cast<int>(scaled)) {
    FailPackage(source, m.object_model_file,
                "object model uses feature " + std::to_string(objects.max_feature_index) +
                    " but the manifest scales " + std::to_string(scaled) + " features");
  }
  for (const PackageLocation& l : m.locations) {
    const std::string who = "location " + std::to_string(l.id) + " (" + l.name + ")";
    const LibsvmModelInfo info =
        InspectLibsvmModel(contents.files.at(l.model_file), source + ":" + l.model_file);
    if (info.max_feature_index > m.location_feature_dim) {
      FailPackage(source, l.model_file,
                  who + ": model uses feature " + std::to_string(info.max_feature_index) +
                      " but location_feature_dim is " + std::to_string(m.location_feature_dim));
    }
    if (info.nr_class > 2) {
      FailPackage(source, l.model_file, who + ": a location model must be binary");
    }
  }
}

}  // namespace

void ValidateRoutePackage(const RoutePackageContents& contents, const std::string& source) {
  CheckManifestShape(contents.manifest, source);
  CheckReferencedFiles(contents, source);
  CheckChecksums(contents, source);
  CheckModelsAgainstManifest(contents, source);
}

std::string RoutePackageReadme(const RoutePackageManifest& m) {
  std::ostringstream out;
  out << "ViewSeq route package: " << m.route_name << "\n\n"
      << "This file is a trained route package (.vsroute, format " << kRoutePackageFormatName << " "
      << m.version_major << "." << m.version_minor << "), a zip archive with everything\n"
      << "the navigation phase of view-based localization needs for one route: "
      << m.locations.size() << " locations\n"
      << "with their poses on the map, the " << m.view_method
      << " views of each location, the object recogniser (libsvm)\n"
      << "and one localization SVM per location (libsvm), the window grid, the feature\n"
      << "scaling, and the Markov filter options.\n\n"
      << "Contents:\n"
      << "  manifest.json   format, route, locations, camera, grid, classes, scaling, and a\n"
      << "                  SHA-256 for every other file\n"
      << "  views/          the training views of each location (PNG)\n"
      << "  models/         objects.svm and one location_NNN.svm per location (libsvm text)\n\n"
      << "Use:\n"
      << "  viewseq package verify ROUTE.vsroute\n"
      << "  viewseq localize --package ROUTE.vsroute --images DIR [--odometry odometry.csv]\n"
      << "                   [--out result.csv]\n\n"
      << "Do not edit the files inside: every file is checked against its checksum when the\n"
      << "package is opened, and a modified package is refused.\n\n"
      << "Generated by " << m.generator << " on " << m.created_utc << " from map "
      << m.source_map_id << ".\n";
  return out.str();
}

std::uint64_t WriteRoutePackage(const RoutePackageContents& input,
                                const std::filesystem::path& path,
                                const WriteRoutePackageOptions& options, const Progress& progress) {
  options.Check();
  RoutePackageContents contents = input;
  RoutePackageManifest& m = contents.manifest;
  m.format_name = std::string(kRoutePackageFormatName);
  m.version_major = kRoutePackageVersionMajor;
  m.version_minor = kRoutePackageVersionMinor;
  if (m.created_utc.empty()) m.created_utc = NowUtc();
  m.checksums.clear();
  const std::string readme_name(kRoutePackageReadmeName);
  if (!contents.files.count(readme_name)) contents.files[readme_name] = RoutePackageReadme(m);
  ValidateRoutePackage(contents, path.string());
  progress.Update(0.0, "checksums");
  for (const auto& [name, data] : contents.files) m.checksums[name] = Sha256Hex(data);

  std::vector<ZipEntry> entries;
  const std::string manifest_text = ManifestToJson(m).dump(2) + "\n";
  entries.push_back({std::string(kRoutePackageManifestName), manifest_text});
  if (!options.signing_key_pem.empty()) {
    entries.push_back(
        {std::string(kRoutePackageSignatureName),
         SignManifest(manifest_text, options.signing_key_pem, options.signing_key_source)});
  }
  entries.push_back({readme_name, contents.files[readme_name]});
  for (auto& [name, data] : contents.files) {
    if (name != readme_name) entries.push_back({name, data});
  }
  WriteZipArchive(path, entries, options.force, progress.Sub(0.05, 1.0));
  return std::filesystem::file_size(path);
}

namespace {

RoutePackageContents ReadRoutePackageBody(const std::filesystem::path& path,
                                          const Progress& progress) {
  const std::string file = path.string();
  // The central directory is checked (entry count, sizes) before anything is inflated, and
  // the manifest before any other entry: an entry it does not list is refused unread.
  const ZipReader reader(path);
  const ZipReader::Entry* manifest_entry = reader.Find(std::string(kRoutePackageManifestName));
  if (!manifest_entry)
    throw InputError(file, 0, "manifest.json", "is missing (not a route package)");
  const std::string manifest_source = file + ":manifest.json";
  constexpr std::uint64_t kMaxManifestBytes = 64ull << 20;
  if (manifest_entry->size > kMaxManifestBytes) {
    throw InputError(manifest_source, 0, "manifest.json",
                     "declares " + std::to_string(manifest_entry->size) +
                         " bytes, more than a manifest may have (64 MiB)");
  }
  const std::string manifest_text = reader.Read(*manifest_entry);
  json j;
  try {
    j = json::parse(manifest_text);
  } catch (const json::parse_error& e) {
    throw InputError(manifest_source, LineOfOffset(manifest_text, e.byte), "json",
                     std::string("not valid JSON: ") + e.what());
  }
  RoutePackageContents contents;
  contents.manifest = ManifestFromJson(j, manifest_source);
  contents.manifest_text = manifest_text;
  if (contents.manifest.checksums.empty()) {
    throw InputError(manifest_source, 0, "files", "lists no checksums");
  }
  constexpr std::uint64_t kMaxSignatureBytes = 64ull << 10;
  for (const ZipReader::Entry& entry : reader.entries()) {
    if (entry.is_directory() || entry.name == kRoutePackageManifestName) continue;
    if (entry.name == kRoutePackageSignatureName) {
      // Signs the manifest, so it cannot be listed in it.
      if (entry.size > kMaxSignatureBytes) {
        throw InputError(file, 0, entry.name, "is too large for a signature");
      }
      contents.signature = reader.Read(entry);
      continue;
    }
    if (!contents.manifest.checksums.count(entry.name)) {
      throw InputError(file, 0, entry.name,
                       "entry is not listed in manifest.json files (added after export?)");
    }
  }
  const std::size_t count = reader.entries().size();
  for (std::size_t i = 0; i < count; ++i) {
    progress.Update(0.8 * static_cast<double>(i) / static_cast<double>(count), "reading package");
    const ZipReader::Entry& entry = reader.entries()[i];
    if (entry.is_directory() || entry.name == kRoutePackageManifestName ||
        entry.name == kRoutePackageSignatureName) {
      continue;
    }
    contents.files[entry.name] = reader.Read(entry);
  }
  progress.Update(0.8, "validating package");
  ValidateRoutePackage(contents, file);
  progress.Update(1.0, "validating package");
  return contents;
}

}  // namespace

RoutePackageContents ReadRoutePackage(const std::filesystem::path& path, const Progress& progress) {
  return NameInputOnBadAlloc(path.string(), [&] { return ReadRoutePackageBody(path, progress); });
}

std::string VerifyRoutePackageSignature(const RoutePackageContents& contents,
                                        const std::vector<std::string>& trusted_keys,
                                        const std::string& package) {
  return VerifyManifestSignature(contents.manifest_text, contents.signature, trusted_keys, package);
}

std::string DescribeRoutePackage(const RoutePackageContents& contents, std::uint64_t size_bytes) {
  const RoutePackageManifest& m = contents.manifest;
  std::ostringstream out;
  std::size_t views = 0, view_bytes = 0, model_bytes = 0;
  for (const PackageLocation& l : m.locations) {
    views += l.view_files.size();
    for (const auto& v : l.view_files) view_bytes += contents.files.at(v).size();
    model_bytes += contents.files.at(l.model_file).size();
  }
  char line[256];
  out << "route package  " << m.route_name << "  (format " << m.format_name << " "
      << m.version_major << "." << m.version_minor << ")\n";
  out << "created        " << m.created_utc << " by " << m.generator << "\n";
  out << "source map     " << m.source_map_id << "\n";
  out << "view method    " << m.view_method << "\n";
  double length = 0;
  for (std::size_t i = 1; i < m.route_polyline.size(); ++i) {
    length += (m.route_polyline[i] - m.route_polyline[i - 1]).norm();
  }
  std::snprintf(line, sizeof(line), "route          %zu vertices, %.1f m\n",
                m.route_polyline.size(), length);
  out << line;
  std::size_t turns = 0;
  for (const auto& l : m.locations) turns += l.at_turn ? 1 : 0;
  out << "locations      " << m.locations.size() << " (" << turns << " at turns), " << views
      << " views\n";
  out << "camera         " << m.camera.ToString() << "\n";
  out << "window grid    " << m.window_grid.cols << " x " << m.window_grid.rows << " windows of "
      << m.window_grid.window_width_px << " x " << m.window_grid.window_height_px << " px\n";
  out << "object classes";
  for (ObjectClass c : m.object_classes) out << " " << ObjectClassName(c);
  out << "\nfeatures       " << m.feature_scaling.lower.size() << " per window;"
      << " location input " << m.location_feature_dim << " values\n";
  std::snprintf(line, sizeof(line),
                "size           %.1f KiB (views %.1f KiB, location models %.1f KiB), %zu files\n",
                static_cast<double>(size_bytes) / 1024.0, static_cast<double>(view_bytes) / 1024.0,
                static_cast<double>(model_bytes) / 1024.0, contents.files.size() + 1);
  out << line;
  if (m.evaluation.is_object()) out << "evaluation     " << m.evaluation.dump() << "\n";
  out << "checksums      " << m.checksums.size() << " files verified (SHA-256)\n";
  return out.str();
}

}  // namespace viewseq
