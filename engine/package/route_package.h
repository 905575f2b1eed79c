#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/core/object_class.h"
#include "engine/core/progress.h"
#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/recognition/libsvm_model_text.h"

namespace viewseq {

// A trained route package (`.vsroute`): a zip holding manifest.json, README.txt, the views of
// every location, the object recogniser model and one localization model per location
// (docs/formats.md, "Route package"). This header speaks plain data so that the demo, the
// command line and the studio can all export; package_export.h binds it to trained models.

inline constexpr std::string_view kRoutePackageFormatName = "viewseq-route";
// Versioning rule: readers accept every package of their major version (minor versions only
// add optional fields, which older readers ignore) and refuse any other major version.
inline constexpr int kRoutePackageVersionMajor = 1;
inline constexpr int kRoutePackageVersionMinor = 3;
inline constexpr std::string_view kRoutePackageManifestName = "manifest.json";
inline constexpr std::string_view kRoutePackageReadmeName = "README.txt";

// One location of the route, as the navigation phase needs it.
struct PackageLocation {
  int id = 0;                           // 0..n-1 in route order; index into the belief vector
  std::string name;                     // the route module's location id ("P03", "P04a")
  int position_index = 0;               // position along the route (a turn has two locations)
  Rigid3d world_from_cam;               // viewpoint in the map frame
  double heading_rad = 0;               // viewing direction, counter-clockwise from +x
  double distance_along_route_m = 0;    // arc length of the viewpoint on the polyline
  bool at_turn = false;                 // one of the two locations placed at a turn
  std::vector<std::string> view_files;  // package entries of its training views (PNG)
  std::string model_file;               // package entry of its localization SVM
};

// How an image is cut into windows for object recognition. The image is `image_width` x
// `image_height` pixels; windows are `window_width_px` x `window_height_px`, laid out in
// `cols` x `rows` cells, row-major from the top left.
struct PackageWindowGrid {
  int image_width = 0;
  int image_height = 0;
  int cols = 0;
  int rows = 0;
  int window_width_px = 0;
  int window_height_px = 0;
  int CellCount() const { return cols * rows; }
};

// Linear scaling of each raw window feature to [target_lower, target_upper] before the
// object SVMs (libsvm's svm-scale convention); one (lower, upper) pair per feature.
struct PackageFeatureScaling {
  std::vector<std::string> feature_names;
  std::vector<double> lower;
  std::vector<double> upper;
  double target_lower = -1.0;
  double target_upper = 1.0;
};

// Everything manifest.json holds. `checksums` is filled by WriteRoutePackage and checked by
// ReadRoutePackage; callers building a package leave it empty.
struct RoutePackageManifest {
  std::string format_name = std::string(kRoutePackageFormatName);
  int version_major = kRoutePackageVersionMajor;
  int version_minor = kRoutePackageVersionMinor;
  std::string created_utc;  // ISO 8601, e.g. 2026-12-14T05:00:00Z; filled on write if empty
  std::string generator;    // "viewseq 0.1.0"
  std::string route_name;
  std::vector<Eigen::Vector2d> route_polyline;  // vertices in map x, y (metres)
  // The spacing the locations were placed at along the route (metres); absent in packages
  // before 1.2.
  std::optional<double> placement_spacing_m;
  std::vector<PackageLocation> locations;
  Camera camera;  // the pinhole camera of the views and of navigation-phase inputs
  PackageWindowGrid window_grid;
  std::vector<ObjectClass> object_classes;  // classes the object recogniser outputs
  PackageFeatureScaling feature_scaling;
  std::string object_model_file = "models/objects.svm";
  int location_feature_dim = 0;  // length of a localization SVM's input vector
  std::string view_method;       // "actual", "proposed" or "scaling"
  std::string source_map_id;
  // Options of the navigation phase (feature encoding, Markov filter) as the localization
  // module writes them; opaque to this module apart from being an object.
  nlohmann::json localization = nlohmann::json::object();
  // Evaluation figures of the training run (rates, frame counts), or null.
  nlohmann::json evaluation;
  // The pipeline settings tree that made the package (docs/formats.md "Pipeline settings"),
  // opaque to this module apart from being an object; null when not recorded (packages before
  // 1.3, or written without them).
  nlohmann::json settings;
  std::map<std::string, std::string> checksums;  // entry name -> SHA-256 hex
};

// A package in memory: the manifest plus the bytes of every other entry except
// manifest.json. README.txt is generated on write when absent.
struct RoutePackageContents {
  RoutePackageManifest manifest;
  std::map<std::string, std::string> files;  // entry name -> bytes
  // Filled by ReadRoutePackage: the exact bytes of manifest.json and of manifest.sig (empty
  // for an unsigned package), for VerifyRoutePackageSignature.
  std::string manifest_text;
  std::string signature;
};

// manifest.json <-> manifest. ManifestFromJson checks the format name and the version rule
// first, then every field; it throws InputError naming `source` and the field.
nlohmann::json ManifestToJson(const RoutePackageManifest& manifest);
RoutePackageManifest ManifestFromJson(const nlohmann::json& json, const std::string& source);

// Checks that `contents` is complete and consistent: names safe, every location's views and
// model present, object model present, models parse, model labels and feature indices fit
// the object classes, the feature scaling and the location feature dimension, and (when
// non-empty) that checksums match. Throws InputError naming `source` and what is wrong.
void ValidateRoutePackage(const RoutePackageContents& contents, const std::string& source);

// The default README.txt of a package.
std::string RoutePackageReadme(const RoutePackageManifest& manifest);

struct WriteRoutePackageOptions {
  bool force = false;  // replace an existing file
  // A private Ed25519 key (PEM, package_signature.h) to sign manifest.json with; the
  // signature is written as the entry manifest.sig. Empty: an unsigned package.
  std::string signing_key_pem;
  std::string signing_key_source;  // the key's file, for messages
  void Check() const {}
};

// Validates `contents`, computes checksums, and writes the package atomically to `path`
// (temporary file beside it, then rename): a failed or cancelled write leaves nothing behind
// and `path` as it was. Throws IoError when `path` exists and !force, InputError when the
// contents are inconsistent, CancelledError. Returns the package size in bytes.
std::uint64_t WriteRoutePackage(const RoutePackageContents& contents,
                                const std::filesystem::path& path,
                                const WriteRoutePackageOptions& options = {},
                                const Progress& progress = {});

// Reads and fully validates a package: zip consistency and CRCs, safe names, manifest format
// and version, every checksum, no entry missing or unlisted, models against grid and classes.
// Throws InputError naming the file and what is wrong; IoError when it cannot be opened.
RoutePackageContents ReadRoutePackage(const std::filesystem::path& path,
                                      const Progress& progress = {});

// Checks the package's manifest.sig against the trusted public keys (package_signature.h):
// throws InputError naming `package` when it is unsigned, signed by an untrusted key, or its
// manifest changed after signing. Returns the signer's key fingerprint.
std::string VerifyRoutePackageSignature(const RoutePackageContents& contents,
                                        const std::vector<std::string>& trusted_keys,
                                        const std::string& package);

// A multi-line human summary (route, locations, camera, grid, method, sizes, evaluation).
std::string DescribeRoutePackage(const RoutePackageContents& contents, std::uint64_t size_bytes);

}  // namespace viewseq
