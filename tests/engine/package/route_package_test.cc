// Route package container: zip entries, zip-slip refusal, manifest schema, checksums, atomic
// writes and the refusals of damaged packages, on synthetic content with real libsvm models.
#include "engine/package/route_package.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>
#include <zip.h>

#include "engine/core/error.h"
#include "engine/package/sha256.h"
#include "engine/package/zip_archive.h"
#include "tests/engine/package/package_fixture.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("viewseq_package_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

RoutePackageContents MakeContents() { return test::MakeTestPackageContents(); }

// Expects `body` to throw InputError whose message contains `needle`.
template <typename Body>
void ExpectRefused(Body body, const std::string& needle) {
  try {
    body();
    ADD_FAILURE() << "not refused; expected a message containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << needle;
  }
}

// Rewrites a package with `edit` applied to its raw entries (a tamperer who knows zip).
void Rezip(const fs::path& package, const std::function<void(std::vector<ZipEntry>&)>& edit) {
  std::vector<ZipEntry> entries = ReadZipArchive(package);
  edit(entries);
  WriteZipArchive(package, entries, true);
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(IsSha256Hex(Sha256Hex("x")));
  EXPECT_FALSE(IsSha256Hex("ABC"));
}

TEST(ZipArchive, EntryNamesThatEscapeAreUnsafe) {
  EXPECT_TRUE(IsSafeArchiveEntryName("manifest.json"));
  EXPECT_TRUE(IsSafeArchiveEntryName("views/P00/0.png"));
  EXPECT_TRUE(IsSafeArchiveEntryName("views/"));
  EXPECT_TRUE(IsSafeArchiveEntryName("a..b/c"));
  for (const char* bad : {"", "/etc/passwd", "../evil", "views/../../evil", "views/..", "./x",
                          "a//b", "C:/x", "a\\b", "views/./x"}) {
    EXPECT_FALSE(IsSafeArchiveEntryName(bad)) << bad;
  }
}

TEST(ZipArchive, RoundTripKeepsEveryByte) {
  const fs::path dir = TempDir("zip");
  std::string binary(3000, '\0');
  for (std::size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>(i * 7);
  const std::vector<ZipEntry> entries = {{"a.txt", "hello"}, {"b/c.bin", binary}, {"d.png", ""}};
  WriteZipArchive(dir / "x.zip", entries, false);
  const std::vector<ZipEntry> read = ReadZipArchive(dir / "x.zip");
  ASSERT_EQ(read.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].name, entries[i].name);
    EXPECT_EQ(read[i].data, entries[i].data);
  }
  EXPECT_THROW(WriteZipArchive(dir / "x.zip", entries, false), IoError);
  EXPECT_THROW(WriteZipArchive(dir / "y.zip", {{"../up", "x"}}, false), InputError);
  EXPECT_THROW(WriteZipArchive(dir / "y.zip", {{"a", "x"}, {"a", "y"}}, false), InputError);
  EXPECT_FALSE(fs::exists(dir / "y.zip"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(ZipArchive, CancelledWriteLeavesNothing) {
  const fs::path dir = TempDir("cancel");
  CancellationToken token;
  token.Cancel();
  EXPECT_THROW(WriteZipArchive(dir / "x.zip", {{"a", "b"}}, false, Progress({}, token)),
               CancelledError);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(ZipArchive, ZipSlipEntryIsRefused) {
  const fs::path dir = TempDir("slip");
  for (const char* name : {"../../evil.sh", "/tmp/evil.sh"}) {
    const fs::path file = dir / "slip.zip";
    fs::remove(file);
    // Crafted with libzip directly: the project's writer refuses such names.
    int error = 0;
    zip_t* archive = zip_open(file.c_str(), ZIP_CREATE | ZIP_EXCL, &error);
    ASSERT_NE(archive, nullptr);
    static const char kData[] = "echo owned";
    zip_source_t* source = zip_source_buffer(archive, kData, sizeof(kData) - 1, 0);
    ASSERT_GE(zip_file_add(archive, name, source, 0), 0);
    ASSERT_EQ(zip_close(archive), 0);
    ExpectRefused([&] { ReadZipArchive(file); },
                  name[0] == '/' ? "absolute path in entry name" : "zip slip");
    ExpectRefused([&] { ReadRoutePackage(file); }, name);
  }
  fs::remove_all(dir);
}

TEST(ZipArchive, AnUnlistedEntryIsRefusedBeforeItIsInflated) {
  // Issue 18, defect 3: three unlisted 900 MB entries of zeros (9 MB on disk) were inflated
  // (2.8 GB) before "not listed in manifest". The manifest is read first now, and an entry it
  // does not list is refused unread: here one whose data is corrupt, so reading it first
  // would have reported the corruption instead.
  const fs::path dir = TempDir("unlisted");
  const fs::path package = dir / "p.vsroute";
  WriteRoutePackage(MakeContents(), package);
  const std::string marker(64, 'Z');
  Rezip(package, [&](std::vector<ZipEntry>& entries) { entries.push_back({"extra.png", marker}); });
  std::string bytes = ReadBytes(package);
  const std::size_t at = bytes.find(marker);  // .png entries are stored, not deflated
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, marker.size(), std::string(64, 'Y'));
  WriteBytes(package, bytes);
  ExpectRefused([&] { ReadRoutePackage(package); },
                "extra.png': entry is not listed in manifest.json files");
  fs::remove_all(dir);
}

TEST(ZipArchive, DeclaredSizesAndEntryCountAreCappedBeforeInflating) {
  const fs::path dir = TempDir("limits");
  const fs::path file = dir / "x.zip";
  WriteZipArchive(file, {{"a.bin", std::string(3000, 'a')}, {"b.bin", std::string(3000, 'b')}},
                  false);
  ZipReadLimits total;
  total.max_total_bytes = 5000;
  ExpectRefused([&] { ReadZipArchive(file, {}, total); },
                "the entries inflate to more than the limit of 5000 bytes together");
  ZipReadLimits one;
  one.max_entry_bytes = 2000;
  ExpectRefused([&] { ReadZipArchive(file, {}, one); }, "exceeds the limit of 2000 bytes");
  ZipReadLimits count;
  count.max_entries = 1;
  ExpectRefused([&] { ReadZipArchive(file, {}, count); }, "has 2 entries, more than the 1");
  EXPECT_EQ(ReadZipArchive(file).size(), 2u);
  fs::remove_all(dir);
}

TEST(LibsvmModel, InspectReadsHeaderAndRefusesTruncation) {
  const std::string text =
      test::TrainLibsvmText(6, 40, 3, [](const auto& x) { return x[5] > 0 ? 1.0 : -1.0; });
  const LibsvmModelInfo info = InspectLibsvmModel(text, "m.svm");
  EXPECT_EQ(info.svm_type, "c_svc");
  EXPECT_EQ(info.kernel_type, "rbf");
  EXPECT_EQ(info.nr_class, 2);
  EXPECT_EQ(info.labels.size(), 2u);
  EXPECT_GT(info.total_sv, 0);
  EXPECT_EQ(info.max_feature_index, 6);
  const std::string truncated = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  ExpectRefused([&] { InspectLibsvmModel(truncated, "m.svm"); }, "truncated model");
  ExpectRefused([&] { InspectLibsvmModel("hello world\n", "m.svm"); }, "unknown libsvm");
}

TEST(RoutePackage, WriteThenReadKeepsEverything) {
  const fs::path dir = TempDir("roundtrip");
  const RoutePackageContents contents = MakeContents();
  const std::uint64_t size = WriteRoutePackage(contents, dir / "test.vsroute");
  EXPECT_EQ(size, fs::file_size(dir / "test.vsroute"));
  const RoutePackageContents read = ReadRoutePackage(dir / "test.vsroute");
  const RoutePackageManifest& m = read.manifest;
  EXPECT_EQ(m.format_name, "viewseq-route");
  EXPECT_EQ(m.version_major, kRoutePackageVersionMajor);
  EXPECT_FALSE(m.created_utc.empty());
  EXPECT_EQ(m.route_name, "test");
  ASSERT_EQ(m.route_polyline.size(), 3u);
  EXPECT_EQ(m.route_polyline[2], Eigen::Vector2d(20, 10));
  EXPECT_EQ(m.placement_spacing_m, std::optional<double>(10.0));
  ASSERT_EQ(m.locations.size(), 3u);
  EXPECT_EQ(m.locations[2].name, "P02");
  EXPECT_LT((m.locations[2].world_from_cam.translation - Eigen::Vector3d(20, 0, 1.2)).norm(),
            1e-12);
  EXPECT_LT(RotationAngleBetween(m.locations[1].world_from_cam.rotation,
                                 contents.manifest.locations[1].world_from_cam.rotation),
            1e-9);
  EXPECT_EQ(m.camera, contents.manifest.camera);
  EXPECT_EQ(m.window_grid.CellCount(), 12);
  EXPECT_EQ(m.object_classes.size(), 5u);
  EXPECT_EQ(m.feature_scaling.upper[3], 0.5);
  EXPECT_EQ(m.location_feature_dim, 60);
  EXPECT_EQ(m.localization["filter"]["p_stay"], 0.6);
  EXPECT_EQ(m.evaluation["recognition_rate"], 100.0);
  EXPECT_EQ(m.settings["synthesis"]["line_of_sight_nearest"], 16);
  // Every file but the manifest has a checksum, README included.
  EXPECT_EQ(m.checksums.size(), contents.files.size() + 1);
  EXPECT_TRUE(read.files.count("README.txt"));
  for (const auto& [name, data] : contents.files) EXPECT_EQ(read.files.at(name), data) << name;
  const std::string summary = DescribeRoutePackage(read, size);
  EXPECT_NE(summary.find("locations      3"), std::string::npos) << summary;
  fs::remove_all(dir);
}

TEST(RoutePackage, NeverOverwritesWithoutForce) {
  const fs::path dir = TempDir("force");
  RoutePackageContents contents = MakeContents();
  WriteRoutePackage(contents, dir / "a.vsroute");
  const std::string before = ReadBytes(dir / "a.vsroute");
  contents.manifest.route_name = "changed";
  EXPECT_THROW(WriteRoutePackage(contents, dir / "a.vsroute"), IoError);
  EXPECT_EQ(ReadBytes(dir / "a.vsroute"), before);
  WriteRoutePackageOptions force;
  force.force = true;
  WriteRoutePackage(contents, dir / "a.vsroute", force);
  EXPECT_EQ(ReadRoutePackage(dir / "a.vsroute").manifest.route_name, "changed");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(RoutePackage, FailedExportLeavesNothingBehind) {
  const fs::path dir = TempDir("failed");
  RoutePackageContents contents = MakeContents();
  contents.files.erase(contents.manifest.locations[1].view_files[0]);
  ExpectRefused([&] { WriteRoutePackage(contents, dir / "a.vsroute"); },
                "location 1 (P01): view 'views/P01/0.png' is missing");
  contents = MakeContents();
  contents.manifest.location_feature_dim = 10;
  ExpectRefused([&] { WriteRoutePackage(contents, dir / "a.vsroute"); },
                "is 10 but the grid's 12 windows x 5 classes make 60");
  contents = MakeContents();
  contents.manifest.window_grid = {64, 48, 2, 3, 32, 16};  // 2 x 3 cells: models use 60 values
  contents.manifest.location_feature_dim = 30;
  ExpectRefused([&] { WriteRoutePackage(contents, dir / "a.vsroute"); },
                "model uses feature 60 but location_feature_dim is 30");
  contents = MakeContents();
  contents.manifest.object_classes = {ObjectClass::kSky, ObjectClass::kTree};
  ExpectRefused([&] { WriteRoutePackage(contents, dir / "a.vsroute"); },
                "not among the manifest's object classes");
  contents = MakeContents();
  contents.manifest.window_grid.image_width = 32;
  ExpectRefused([&] { WriteRoutePackage(contents, dir / "a.vsroute"); }, "differs from the camera");
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

class DamagedPackage : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir("damaged");
    contents_ = MakeContents();
    path_ = dir_ / "route.vsroute";
    WriteRoutePackage(contents_, path_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, path_;
  RoutePackageContents contents_;
};

TEST_F(DamagedPackage, FlippedByteInModelIsRefused) {
  // On disk: the zip's CRC of the model entry no longer matches.
  std::string bytes = ReadBytes(path_);
  const std::string name = contents_.manifest.locations[1].model_file;
  const std::size_t header = bytes.find(name);  // the local header's copy of the name
  ASSERT_NE(header, std::string::npos);
  const std::size_t data = header + name.size() + 40;
  bytes[data] = static_cast<char>(bytes[data] ^ 0x10);
  WriteBytes(path_, bytes);
  ExpectRefused([&] { ReadRoutePackage(path_); }, "'" + name + "': entry is corrupted");
}

TEST_F(DamagedPackage, ModelChangedInsideAValidZipFailsItsChecksum) {
  const std::string name = contents_.manifest.locations[2].model_file;
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    for (ZipEntry& e : entries) {
      if (e.name == name) e.data[e.data.find("rho") + 4] ^= 1;
    }
  });
  ExpectRefused([&] { ReadRoutePackage(path_); }, "'" + name + "': SHA-256 checksum mismatch");
}

TEST_F(DamagedPackage, MissingViewIsRefused) {
  const std::string view = contents_.manifest.locations[0].view_files[1];
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    std::erase_if(entries, [&](const ZipEntry& e) { return e.name == view; });
  });
  ExpectRefused([&] { ReadRoutePackage(path_); },
                "location 0 (P00): view '" + view + "' is missing from the package");
}

TEST_F(DamagedPackage, UnknownManifestVersionIsRefused) {
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    for (ZipEntry& e : entries) {
      if (e.name != "manifest.json") continue;
      nlohmann::json j = nlohmann::json::parse(e.data);
      j["version"] = "2.0";
      e.data = j.dump(2);
    }
  });
  ExpectRefused([&] { ReadRoutePackage(path_); }, "unsupported package format version 2.0");
}

TEST_F(DamagedPackage, NewerMinorVersionWithExtraFieldsIsRead) {
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    for (ZipEntry& e : entries) {
      if (e.name != "manifest.json") continue;
      nlohmann::json j = nlohmann::json::parse(e.data);
      j["version"] = "1.7";
      j["something_new"] = {1, 2, 3};
      e.data = j.dump(2);
    }
  });
  EXPECT_EQ(ReadRoutePackage(path_).manifest.version_minor, 7);
}

TEST_F(DamagedPackage, AnOlderManifestWithoutThePlacementSpacingIsRead) {
  // Packages before 1.2 do not record the spacing; a recorded one must be positive.
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    for (ZipEntry& e : entries) {
      if (e.name != "manifest.json") continue;
      nlohmann::json j = nlohmann::json::parse(e.data);
      j["version"] = "1.1";
      j["route"].erase("placement_spacing_m");
      e.data = j.dump(2);
    }
  });
  EXPECT_FALSE(ReadRoutePackage(path_).manifest.placement_spacing_m.has_value());
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    for (ZipEntry& e : entries) {
      if (e.name != "manifest.json") continue;
      nlohmann::json j = nlohmann::json::parse(e.data);
      j["route"]["placement_spacing_m"] = -3;
      e.data = j.dump(2);
    }
  });
  ExpectRefused([&] { ReadRoutePackage(path_); }, "placement_spacing_m");
}

TEST_F(DamagedPackage, SettingsAreOptionalButMustBeAnObject) {
  // Packages before 1.3 do not record the settings that made them.
  auto set_settings = [&](const nlohmann::json* settings) {
    Rezip(path_, [&](std::vector<ZipEntry>& entries) {
      for (ZipEntry& e : entries) {
        if (e.name != "manifest.json") continue;
        nlohmann::json j = nlohmann::json::parse(e.data);
        if (settings) {
          j["settings"] = *settings;
        } else {
          j["version"] = "1.2";
          j.erase("settings");
        }
        e.data = j.dump(2);
      }
    });
  };
  set_settings(nullptr);
  EXPECT_TRUE(ReadRoutePackage(path_).manifest.settings.is_null());
  const nlohmann::json wrong = "fast";
  set_settings(&wrong);
  ExpectRefused([&] { ReadRoutePackage(path_); }, "settings");
}

TEST_F(DamagedPackage, AddedEntryAndBrokenManifestAreRefused) {
  Rezip(path_, [&](std::vector<ZipEntry>& entries) { entries.push_back({"extra.bin", "x"}); });
  ExpectRefused([&] { ReadRoutePackage(path_); }, "extra.bin': entry is not listed");
  Rezip(path_, [&](std::vector<ZipEntry>& entries) {
    std::erase_if(entries, [](const ZipEntry& e) { return e.name == "extra.bin"; });
    for (ZipEntry& e : entries) {
      if (e.name == "manifest.json") e.data = "{\n  \"format\": \"viewseq-route\",\n  oops\n}";
    }
  });
  ExpectRefused([&] { ReadRoutePackage(path_); }, "manifest.json:3");
}

TEST_F(DamagedPackage, TruncatedFileIsRefused) {
  const std::string bytes = ReadBytes(path_);
  WriteBytes(path_, bytes.substr(0, bytes.size() / 2));
  ExpectRefused([&] { ReadRoutePackage(path_); }, "truncated");
  WriteBytes(path_, "not a zip at all");
  ExpectRefused([&] { ReadRoutePackage(path_); }, "not a zip archive");
}

}  // namespace
}  // namespace viewseq
