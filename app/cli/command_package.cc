// `viewseq package verify X.vsroute`: reads and validates a route package, prints its summary.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/package/package_signature.h"
#include "engine/package/route_navigator.h"
#include "engine/package/route_package.h"

namespace viewseq::cli {
namespace {

int RunVerify(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("expects one package file");
  const std::filesystem::path path = args.positional()[0];
  // The trusted keys are the caller's input: a bad key file is bad input, not a refusal.
  std::vector<std::string> trusted;
  if (auto keys = args.Get("trusted")) trusted = ReadTrustedKeys(*keys);
  try {
    const RoutePackageContents contents = ReadRoutePackage(path);
    std::string signer;
    if (!trusted.empty()) signer = VerifyRoutePackageSignature(contents, trusted, path.string());
    // Loading the models checks them the way the navigation phase uses them.
    const RouteNavigator navigator(contents);
    std::cout << DescribeRoutePackage(contents, std::filesystem::file_size(path));
    if (!signer.empty()) {
      std::cout << "signature      valid, by trusted key " << signer << "\n";
    } else {
      std::cout << "signature      " << (contents.signature.empty() ? "none" : "not checked")
                << " (give --trusted KEYS to require one)\n";
    }
    std::cout << "package OK: " << path.string() << "\n";
    return 0;
  } catch (const Error& e) {
    // A refused package is this command's answer, not a usage error: exit 1.
    std::cerr << "package REFUSED: " << e.what() << "\n";
    return 1;
  }
}

const CommandRegistrar kVerify({
    "package verify",
    "check a route package (format, version, checksums, models) and print its summary",
    "X.vsroute",
    {{"trusted", "KEYS",
      "require a signature by one of these public keys (a .pub file or a folder of them)", ""}},
    RunVerify,
});

int RunKeygen(const Args& args) {
  const std::filesystem::path out = args.Require("out");
  const std::string fingerprint = WriteSigningKeyPair(out);
  std::printf("wrote %s (private, keep it secret) and %s.pub (give it to the robots); key %s\n",
              out.string().c_str(), out.string().c_str(), fingerprint.c_str());
  return 0;
}

const CommandRegistrar kKeygen({
    "package keygen",
    "make an Ed25519 key pair to sign route packages with (export --sign)",
    "",
    {{"out", "KEY", "private key to write (KEY.pub gets the public key); never replaced", ""}},
    RunKeygen,
});

}  // namespace
}  // namespace viewseq::cli
