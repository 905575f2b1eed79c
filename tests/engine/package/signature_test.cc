// Signed route packages: Ed25519 over manifest.json (which lists every entry's SHA-256).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/package/package_signature.h"
#include "engine/package/route_package.h"
#include "engine/package/sha256.h"
#include "engine/package/zip_archive.h"
#include "tests/engine/package/package_fixture.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

class Signature : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("viewseq_signature_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fingerprint_ = WriteSigningKeyPair(dir_ / "publisher.key");
    WriteRoutePackageOptions sign;
    sign.signing_key_pem = ReadSigningKey(dir_ / "publisher.key");
    sign.signing_key_source = (dir_ / "publisher.key").string();
    WriteRoutePackage(test::MakeTestPackageContents(), signed_package(), sign);
    WriteRoutePackage(test::MakeTestPackageContents(), dir_ / "unsigned.vsroute");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path signed_package() const { return dir_ / "signed.vsroute"; }
  std::vector<std::string> Trusted() const { return ReadTrustedKeys(dir_ / "publisher.key.pub"); }

  // Expects verification of `package` against `trusted` to be refused with `words`.
  void ExpectRefused(const fs::path& package, const std::vector<std::string>& trusted,
                     const std::string& words) {
    const RoutePackageContents contents = ReadRoutePackage(package);
    try {
      VerifyRoutePackageSignature(contents, trusted, package.string());
      ADD_FAILURE() << "accepted; expected: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(package.string()), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
  std::string fingerprint_;
};

TEST_F(Signature, ASignedPackageVerifiesWithItsPublishersKey) {
  struct stat info {};
  ASSERT_EQ(::stat((dir_ / "publisher.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  EXPECT_EQ(fingerprint_.size(), 16u);
  const RoutePackageContents contents = ReadRoutePackage(signed_package());
  EXPECT_FALSE(contents.signature.empty());
  EXPECT_EQ(VerifyRoutePackageSignature(contents, Trusted(), signed_package().string()),
            fingerprint_);
  // A folder of .pub files is a set of trusted keys too.
  EXPECT_EQ(ReadTrustedKeys(dir_).size(), 1u);
  // A key is never replaced.
  EXPECT_THROW(WriteSigningKeyPair(dir_ / "publisher.key"), IoError);
}

TEST_F(Signature, AModelChangedWithItsChecksumRecomputedIsRefused) {
  // The attack of issue 18: change a model and recompute its SHA-256 in manifest.json. The
  // package stays consistent ("package OK" without trusted keys), but not signed any more.
  std::vector<ZipEntry> entries = ReadZipArchive(signed_package());
  std::string* manifest = nullptr;
  std::string model_name;
  for (ZipEntry& e : entries) {
    if (e.name == "manifest.json") manifest = &e.data;
    if (e.name.rfind("models/location_", 0) == 0 && model_name.empty()) model_name = e.name;
  }
  ASSERT_NE(manifest, nullptr);
  ASSERT_FALSE(model_name.empty());
  for (ZipEntry& e : entries) {
    if (e.name != model_name) continue;
    const std::string old_sha = Sha256Hex(e.data);
    e.data += "\n";  // still a valid libsvm model
    const std::size_t at = manifest->find(old_sha);
    ASSERT_NE(at, std::string::npos);
    manifest->replace(at, old_sha.size(), Sha256Hex(e.data));
  }
  const fs::path tampered = dir_ / "tampered.vsroute";
  WriteZipArchive(tampered, entries, false);
  EXPECT_NO_THROW(ReadRoutePackage(tampered));  // consistent, as before
  ExpectRefused(tampered, Trusted(), "the signature does not match manifest.json");
}

TEST_F(Signature, AnUnsignedPackageOrAnotherSignerIsRefusedWhenKeysAreTrusted) {
  ExpectRefused(dir_ / "unsigned.vsroute", Trusted(), "the package is not signed");
  WriteSigningKeyPair(dir_ / "other.key");
  ExpectRefused(signed_package(), ReadTrustedKeys(dir_ / "other.key.pub"),
                "which is not one of the trusted keys");
  // A private key or a random file is not a trusted key.
  EXPECT_THROW(ReadTrustedKeys(dir_ / "publisher.key"), InputError);
  EXPECT_THROW(ReadTrustedKeys(dir_ / "unsigned.vsroute"), InputError);
  EXPECT_THROW(ReadSigningKey(dir_ / "publisher.key.pub"), InputError);
}

}  // namespace
}  // namespace viewseq
