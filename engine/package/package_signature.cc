#include "engine/package/package_signature.h"

#include <cerrno>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/package/sha256.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

struct PkeyFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
struct CtxFree {
  void operator()(EVP_PKEY_CTX* ctx) const { EVP_PKEY_CTX_free(ctx); }
};
struct MdCtxFree {
  void operator()(EVP_MD_CTX* ctx) const { EVP_MD_CTX_free(ctx); }
};
struct BioFree {
  void operator()(BIO* bio) const { BIO_free(bio); }
};
using Pkey = std::unique_ptr<EVP_PKEY, PkeyFree>;
using Bio = std::unique_ptr<BIO, BioFree>;

std::string Hex(const unsigned char* bytes, std::size_t size) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (std::size_t i = 0; i < size; ++i) {
    hex.push_back(kHex[bytes[i] >> 4]);
    hex.push_back(kHex[bytes[i] & 0xf]);
  }
  return hex;
}

// Decodes lower- or upper-case hex of exactly `size` bytes; empty on any other input.
std::string Unhex(std::string_view hex, std::size_t size) {
  if (hex.size() != 2 * size) return "";
  std::string bytes;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    int value = 0;
    for (std::size_t k = 0; k < 2; ++k) {
      const char c = hex[i + k];
      const int digit = c >= '0' && c <= '9'   ? c - '0'
                        : c >= 'a' && c <= 'f' ? c - 'a' + 10
                        : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                               : -1;
      if (digit < 0) return "";
      value = value * 16 + digit;
    }
    bytes.push_back(static_cast<char>(value));
  }
  return bytes;
}

std::string RawPublicKey(EVP_PKEY* key) {
  unsigned char raw[32];
  std::size_t size = sizeof raw;
  if (EVP_PKEY_get_raw_public_key(key, raw, &size) != 1 || size != sizeof raw) return "";
  return std::string(reinterpret_cast<const char*>(raw), size);
}

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(size));
}

// Creates `path` (refusing an existing one) with `mode` and writes `text`.
void WriteNewFile(const fs::path& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, mode);
  if (fd < 0) {
    throw IoError("cannot create '" + path.string() + "': " + std::strerror(errno) +
                  (errno == EEXIST ? " (a key is never replaced; choose another path)" : ""));
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) {
      ::close(fd);
      ::unlink(path.c_str());
      throw IoError("cannot write '" + path.string() + "'");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    ::unlink(path.c_str());
    throw IoError("cannot write '" + path.string() + "'");
  }
}

}  // namespace

std::string KeyFingerprint(std::string_view raw_public_key) {
  return Sha256Hex(raw_public_key).substr(0, 16);
}

std::string WriteSigningKeyPair(const fs::path& private_key) {
  std::unique_ptr<EVP_PKEY_CTX, CtxFree> ctx(EVP_PKEY_CTX_new_id(EVP_PKEY_ED25519, nullptr));
  EVP_PKEY* generated = nullptr;
  if (!ctx || EVP_PKEY_keygen_init(ctx.get()) != 1 || EVP_PKEY_keygen(ctx.get(), &generated) != 1) {
    throw ComputationError("Ed25519 key generation failed in libcrypto");
  }
  const Pkey key(generated);
  const Bio private_bio(BIO_new(BIO_s_mem())), public_bio(BIO_new(BIO_s_mem()));
  if (!private_bio || !public_bio ||
      PEM_write_bio_PrivateKey(private_bio.get(), key.get(), nullptr, nullptr, 0, nullptr,
                               nullptr) != 1 ||
      PEM_write_bio_PUBKEY(public_bio.get(), key.get()) != 1) {
    throw ComputationError("cannot encode the Ed25519 key as PEM");
  }
  fs::path public_key = private_key;
  public_key += ".pub";
  std::error_code error;
  if (fs::exists(public_key, error)) {
    throw IoError("cannot create '" + public_key.string() +
                  "': it exists (a key is never replaced; choose another path)");
  }
  WriteNewFile(private_key, BioText(private_bio.get()), 0600);
  try {
    WriteNewFile(public_key, BioText(public_bio.get()), 0644);
  } catch (...) {
    fs::remove(private_key, error);
    throw;
  }
  return KeyFingerprint(RawPublicKey(key.get()));
}

std::string ReadSigningKey(const fs::path& private_key) {
  const std::string pem = ReadFileToString(private_key);
  const Bio bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
  const Pkey key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key || EVP_PKEY_get_id(key.get()) != EVP_PKEY_ED25519) {
    throw InputError(private_key.string(), 0, "",
                     "is not an Ed25519 private key in PEM (make one with viewseq package keygen)");
  }
  return pem;
}

std::string SignManifest(std::string_view manifest, const std::string& private_key_pem,
                         const std::string& key_source) {
  const Bio bio(BIO_new_mem_buf(private_key_pem.data(), static_cast<int>(private_key_pem.size())));
  const Pkey key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key || EVP_PKEY_get_id(key.get()) != EVP_PKEY_ED25519) {
    throw InputError(key_source, 0, "", "is not an Ed25519 private key in PEM");
  }
  std::unique_ptr<EVP_MD_CTX, MdCtxFree> ctx(EVP_MD_CTX_new());
  unsigned char signature[64];
  std::size_t size = sizeof signature;
  if (!ctx || EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, key.get()) != 1 ||
      EVP_DigestSign(ctx.get(), signature, &size,
                     reinterpret_cast<const unsigned char*>(manifest.data()),
                     manifest.size()) != 1 ||
      size != sizeof signature) {
    throw ComputationError("Ed25519 signing failed in libcrypto");
  }
  const std::string raw = RawPublicKey(key.get());
  const nlohmann::json entry = {
      {"format", "viewseq-route-signature"},
      {"version", 1},
      {"algorithm", "ed25519"},
      {"public_key", Hex(reinterpret_cast<const unsigned char*>(raw.data()), raw.size())},
      {"signature", Hex(signature, size)}};
  return entry.dump(2) + "\n";
}

std::vector<std::string> ReadTrustedKeys(const fs::path& file_or_folder) {
  std::vector<fs::path> files;
  std::error_code error;
  if (fs::is_directory(file_or_folder, error)) {
    for (const auto& entry : fs::directory_iterator(file_or_folder, error)) {
      if (entry.path().extension() == ".pub") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(file_or_folder);
  }
  std::vector<std::string> keys;
  for (const fs::path& file : files) {
    const std::string pem = ReadFileToString(file);
    const Bio bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
    int in_file = 0;
    while (true) {
      Pkey key(PEM_read_bio_PUBKEY(bio.get(), nullptr, nullptr, nullptr));
      if (!key) break;
      if (EVP_PKEY_get_id(key.get()) != EVP_PKEY_ED25519) {
        throw InputError(file.string(), 0, "", "holds a public key that is not Ed25519");
      }
      keys.push_back(RawPublicKey(key.get()));
      ++in_file;
    }
    if (in_file == 0) {
      throw InputError(file.string(), 0, "",
                       "holds no Ed25519 public key in PEM (the .pub of viewseq package keygen)");
    }
  }
  if (keys.empty()) {
    throw InputError(file_or_folder.string(), 0, "", "holds no trusted public key (*.pub)");
  }
  return keys;
}

std::string VerifyManifestSignature(std::string_view manifest, std::string_view signature_entry,
                                    const std::vector<std::string>& trusted_keys,
                                    const std::string& package) {
  const std::string source = package + ":" + std::string(kRoutePackageSignatureName);
  if (signature_entry.empty()) {
    throw InputError(package, 0, std::string(kRoutePackageSignatureName),
                     "the package is not signed, and trusted keys were given");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(signature_entry);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, "", std::string("not valid JSON: ") + e.what());
  }
  auto text = [&](const char* field) {
    if (!j.is_object() || !j.contains(field) || !j[field].is_string()) {
      throw InputError(source, 0, field, "is missing or not a string");
    }
    return j[field].get<std::string>();
  };
  if (text("format") != "viewseq-route-signature") {
    throw InputError(source, 0, "format", "must be \"viewseq-route-signature\"");
  }
  if (text("algorithm") != "ed25519") {
    throw InputError(source, 0, "algorithm", "must be \"ed25519\"");
  }
  const std::string raw_key = Unhex(text("public_key"), 32);
  const std::string signature = Unhex(text("signature"), 64);
  if (raw_key.empty()) throw InputError(source, 0, "public_key", "must be 64 hex digits");
  if (signature.empty()) throw InputError(source, 0, "signature", "must be 128 hex digits");
  bool trusted = false;
  for (const std::string& key : trusted_keys) trusted |= key == raw_key;
  if (!trusted) {
    throw InputError(
        package, 0, std::string(kRoutePackageSignatureName),
        "signed by key " + KeyFingerprint(raw_key) + ", which is not one of the trusted keys");
  }
  const Pkey key(EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr,
                                             reinterpret_cast<const unsigned char*>(raw_key.data()),
                                             raw_key.size()));
  std::unique_ptr<EVP_MD_CTX, MdCtxFree> ctx(EVP_MD_CTX_new());
  if (!key || !ctx || EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, key.get()) != 1) {
    throw ComputationError("Ed25519 verification could not start in libcrypto");
  }
  const int ok = EVP_DigestVerify(
      ctx.get(), reinterpret_cast<const unsigned char*>(signature.data()), signature.size(),
      reinterpret_cast<const unsigned char*>(manifest.data()), manifest.size());
  if (ok != 1) {
    throw InputError(package, 0, std::string(kRoutePackageSignatureName),
                     "the signature does not match manifest.json: the manifest was changed "
                     "after it was signed");
  }
  return KeyFingerprint(raw_key);
}

}  // namespace viewseq
