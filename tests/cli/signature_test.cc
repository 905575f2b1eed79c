// Signed route packages on the command line: package keygen, export --sign (engine side),
// package verify --trusted and localize --trusted, with exact exit codes.
#include <gtest/gtest.h>

#include "engine/package/package_signature.h"
#include "engine/package/route_package.h"
#include "engine/package/sha256.h"
#include "engine/package/zip_archive.h"
#include "tests/cli/cli_fixture.h"
#include "tests/engine/package/package_fixture.h"

namespace viewseq::cli_test {
namespace {

using CliSignature = CliFixture;

TEST_F(CliSignature, OnlyAPackageSignedByATrustedKeyIsAccepted) {
  const fs::path key = root_ / "publisher.key";
  const RunResult r = Run({"package", "keygen", "--out", key.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(root_ / "publisher.key.pub"));
  // A key is never replaced.
  ExpectRefused({"package", "keygen", "--out", key.string()}, key, "a key is never replaced");

  WriteRoutePackageOptions sign;
  sign.signing_key_pem = ReadSigningKey(key);
  const fs::path signed_package = root_ / "signed.vsroute";
  const fs::path unsigned_package = root_ / "unsigned.vsroute";
  WriteRoutePackage(test::MakeTestPackageContents(), signed_package, sign);
  WriteRoutePackage(test::MakeTestPackageContents(), unsigned_package);
  const std::string trusted = (root_ / "publisher.key.pub").string();

  ExpectRefused({"package", "verify", unsigned_package.string(), "--trusted", trusted}, root_,
                "package REFUSED: " + unsigned_package.string() +
                    ": field 'manifest.sig': the package is not signed");

  // A model changed and its checksum recomputed: consistent (the engine test shows it reads
  // as before), refused with trusted keys. The test package's models are not loadable by the
  // navigator, so acceptance of a good signature is shown by the engine test
  // (package/Signature.ASignedPackageVerifiesWithItsPublishersKey); here every refusal is the
  // signature check's, which comes first.
  std::vector<ZipEntry> entries = ReadZipArchive(signed_package);
  std::string* manifest = nullptr;
  for (ZipEntry& e : entries) {
    if (e.name == "manifest.json") manifest = &e.data;
  }
  ASSERT_NE(manifest, nullptr);
  for (ZipEntry& e : entries) {
    if (e.name != "models/location_0.svm") continue;
    const std::string old_sha = Sha256Hex(e.data);
    e.data += "\n";
    manifest->replace(manifest->find(old_sha), old_sha.size(), Sha256Hex(e.data));
  }
  const fs::path tampered = root_ / "tampered.vsroute";
  WriteZipArchive(tampered, entries, false);
  ExpectRefused({"package", "verify", tampered.string(), "--trusted", trusted}, root_,
                "the signature does not match manifest.json");
  ExpectRefused({"localize", "--package", tampered.string(), "--images",
                 (dataset() / "images").string(), "--trusted", trusted},
                root_, "the signature does not match manifest.json");
  ExpectRefused({"localize", "--package", unsigned_package.string(), "--images",
                 (dataset() / "images").string(), "--trusted", trusted},
                root_, "the package is not signed");
  // Trusting a private key by mistake is bad input.
  ExpectRefused({"package", "verify", signed_package.string(), "--trusted", key.string()}, root_,
                "holds no Ed25519 public key");
}

}  // namespace
}  // namespace viewseq::cli_test
