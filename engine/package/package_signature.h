#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace viewseq {

// Signed route packages (docs/formats.md, "Route package", trust model). The publisher signs
// the exact bytes of manifest.json with an Ed25519 key (OpenSSL libcrypto); the manifest lists
// every other entry's SHA-256, so the signature covers the whole package. The signature is
// the entry `manifest.sig`:
//   {"format": "viewseq-route-signature", "version": 1, "algorithm": "ed25519",
//    "public_key": "<64 hex: the signer's raw public key>", "signature": "<128 hex>"}
// A reader given trusted public keys accepts a package only when manifest.sig verifies with
// one of them; without trusted keys, a signature is not checked.

inline constexpr std::string_view kRoutePackageSignatureName = "manifest.sig";

// Writes a new Ed25519 key pair: the private key (PKCS#8 PEM, file mode 0600) at
// `private_key` and the public key (PEM) at `<private_key>.pub`. Refuses (IoError) to replace
// either file. Returns the public key's fingerprint (KeyFingerprint).
std::string WriteSigningKeyPair(const std::filesystem::path& private_key);

// The first 16 hex digits of the SHA-256 of a raw 32-byte public key, to name a key.
std::string KeyFingerprint(std::string_view raw_public_key);

// Reads a private signing key (PEM). Throws InputError naming the file when it is not an
// Ed25519 private key.
std::string ReadSigningKey(const std::filesystem::path& private_key);

// Signs `manifest` with the private key PEM `private_key_pem` and returns the manifest.sig
// entry text. Throws InputError when the key is unusable.
std::string SignManifest(std::string_view manifest, const std::string& private_key_pem,
                         const std::string& key_source);

// Trusted public keys, raw 32 bytes each, from a .pub file (one or more PEM blocks) or a
// folder of .pub files. Throws InputError naming the file for anything that is not an Ed25519
// public key, and when no key is found.
std::vector<std::string> ReadTrustedKeys(const std::filesystem::path& file_or_folder);

// Checks `signature_entry` (the text of manifest.sig; empty when the package has none)
// against `manifest` and the trusted keys. Throws InputError naming `package` when the
// package is unsigned, the entry is malformed, the signer is not trusted or the signature
// does not match. Returns the signer's fingerprint.
std::string VerifyManifestSignature(std::string_view manifest, std::string_view signature_entry,
                                    const std::vector<std::string>& trusted_keys,
                                    const std::string& package);

}  // namespace viewseq
