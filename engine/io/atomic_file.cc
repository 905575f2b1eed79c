#include "engine/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include <fcntl.h>

#include "engine/core/error.h"
#include "engine/core/log.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

std::string RandomHex() {
  // random_device alone may be deterministic on some platforms; a process-wide counter keeps
  // names distinct within one process regardless.
  static std::atomic<unsigned long long> counter{0};
  static const unsigned long long process_salt = [] {
    std::random_device device;
    return (static_cast<unsigned long long>(device()) << 32) ^ device();
  }();
  unsigned long long value = process_salt ^ (0x9e3779b97f4a7c15ULL * (++counter));
  value ^= value >> 31;
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", value);
  return buffer;
}

void EnsureParent(const fs::path& path) {
  const fs::path parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code error;
  fs::create_directories(parent, error);
  if (error) throw IoError("cannot create folder '" + parent.string() + "': " + error.message());
}

void RemoveQuietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove_all(path, ignored);
}

}  // namespace

fs::path UniqueSiblingPath(const fs::path& path, const std::string& tag) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path candidate = path;
    candidate += "." + tag + "-" + RandomHex();
    std::error_code error;
    if (!fs::exists(candidate, error)) return candidate;
  }
  throw IoError("cannot find a free temporary name beside '" + path.string() + "'");
}

namespace {

// A free temporary name beside `path` that keeps its extension (`out.tmp-<hex>.png`), because
// writers such as cv::imwrite choose the format by the extension.
fs::path TemporaryPathKeepingExtension(const fs::path& path) {
  const fs::path stem = path.parent_path() / path.stem();
  const fs::path candidate = UniqueSiblingPath(stem, "tmp");
  fs::path temporary = candidate;
  temporary += path.extension();
  std::error_code error;
  return fs::exists(temporary, error) ? UniqueSiblingPath(path, "tmp") : temporary;
}

}  // namespace

namespace {

// Moves the written temporary file to `path` when no file is there; throws IoError otherwise.
void LinkIntoPlace(const fs::path& temporary, const fs::path& path) {
  std::error_code error;
  fs::create_hard_link(temporary, path, error);
  if (!error) {
    RemoveQuietly(temporary);
    return;
  }
  const bool exists = error == std::errc::file_exists || fs::exists(path);
  if (!exists) {
    error.clear();
    fs::rename(temporary, path, error);
  }
  if (exists || error) {
    RemoveQuietly(temporary);
    if (exists) throw IoError(path.string() + ": file exists (use force to replace it)");
    throw IoError("cannot move the written file to '" + path.string() + "': " + error.message());
  }
}

}  // namespace

void WriteAtomicallyWith(const fs::path& path, const std::function<void(const fs::path&)>& write,
                         ExistingTarget existing) {
  EnsureParent(path);
  const fs::path temporary = TemporaryPathKeepingExtension(path);
  try {
    write(temporary);
  } catch (...) {
    RemoveQuietly(temporary);
    throw;
  }
  std::error_code error;
  if (!fs::exists(temporary, error)) {
    throw IoError("writing '" + path.string() + "' produced no file");
  }
  if (existing == ExistingTarget::kKeep) {
    LinkIntoPlace(temporary, path);
    return;
  }
  fs::rename(temporary, path, error);
  if (error) {
    RemoveQuietly(temporary);
    throw IoError("cannot replace '" + path.string() + "': " + error.message());
  }
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  WriteAtomicallyWith(path, [&](const fs::path& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot open '" + temporary.string() + "' for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw IoError("cannot write '" + path.string() + "' (disk full?)");
  });
}

void WriteFileAtomically(const fs::path& path, const std::vector<unsigned char>& bytes) {
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string ReadFileToString(const fs::path& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) throw IoError("'" + path.string() + "' is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path.string() + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError("cannot read '" + path.string() + "'");
  return buffer.str();
}

AtomicDirectory::AtomicDirectory(fs::path target) : target_(std::move(target)) {
  if (target_.empty()) throw IoError("AtomicDirectory: empty target path");
  // A trailing separator would give the staging folder a name inside the target.
  if (!target_.has_filename()) target_ = target_.parent_path();
  EnsureParent(target_);
  if (const auto recovered = RecoverLeftOverOutput(target_)) {
    LogWarning("'" + target_.string() +
               "' was missing after an interrupted replacement; put back '" + recovered->string() +
               "'");
  }
  staging_ = UniqueSiblingPath(target_, "partial");
  std::error_code error;
  fs::create_directory(staging_, error);
  if (error) {
    throw IoError("cannot create staging folder '" + staging_.string() + "': " + error.message());
  }
}

AtomicDirectory::~AtomicDirectory() {
  if (!committed_ && !staging_.empty()) RemoveQuietly(staging_);
}

AtomicDirectory::AtomicDirectory(AtomicDirectory&& other) noexcept
    : target_(std::move(other.target_)),
      staging_(std::move(other.staging_)),
      committed_(other.committed_) {
  other.staging_.clear();
  other.committed_ = true;
}

AtomicDirectory& AtomicDirectory::operator=(AtomicDirectory&& other) noexcept {
  if (this != &other) {
    if (!committed_ && !staging_.empty()) RemoveQuietly(staging_);
    target_ = std::move(other.target_);
    staging_ = std::move(other.staging_);
    committed_ = other.committed_;
    other.staging_.clear();
    other.committed_ = true;
  }
  return *this;
}

namespace {

// renameat2(2) with `flags`; returns 0 or the errno.
int Rename2(const fs::path& from, const fs::path& to, unsigned int flags) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0) return 0;
  return errno;
}

// The file systems that cannot exchange (no RENAME_EXCHANGE support) answer one of these.
bool ExchangeUnsupported(int error) {
  return error == EINVAL || error == ENOSYS || error == ENOTSUP;
}

}  // namespace

void AtomicDirectory::Commit() {
  if (committed_) throw IoError("folder '" + target_.string() + "' was already committed");
  std::error_code error;
  if (!fs::exists(fs::symlink_status(target_, error))) {
    // Nothing to replace. RENAME_NOREPLACE: a target that appeared meanwhile is exchanged below.
    int result = Rename2(staging_, target_, RENAME_NOREPLACE);
    if (ExchangeUnsupported(result)) {
      fs::rename(staging_, target_, error);
      result = error ? error.value() : 0;
    }
    if (result == 0) {
      committed_ = true;
      return;
    }
    if (result != EEXIST) {
      throw IoError("cannot move '" + staging_.string() + "' to '" + target_.string() +
                    "': " + std::generic_category().message(result));
    }
  }
  // One step: the target becomes the new folder and the staging name the previous output, so
  // that at every moment the target is complete (a kill leaves a deletable `.partial-*`).
  const int result = Rename2(staging_, target_, RENAME_EXCHANGE);
  if (result == 0) {
    committed_ = true;
    RemoveQuietly(staging_);
    return;
  }
  if (!ExchangeUnsupported(result)) {
    throw IoError("cannot replace '" + target_.string() + "' by '" + staging_.string() +
                  "': " + std::generic_category().message(result));
  }
  // A file system without RENAME_EXCHANGE: move the previous output aside first. A kill
  // between the two renames leaves it as `<target>.old-*`, which the next AtomicDirectory for
  // the same target puts back (RecoverLeftOver).
  const fs::path previous = UniqueSiblingPath(target_, "old");
  fs::rename(target_, previous, error);
  if (error) {
    throw IoError("cannot move the previous '" + target_.string() + "' aside: " + error.message());
  }
  fs::rename(staging_, target_, error);
  if (error) {
    const std::string message = error.message();
    std::error_code restore_error;
    fs::rename(previous, target_, restore_error);
    throw IoError("cannot move '" + staging_.string() + "' to '" + target_.string() +
                  "': " + message);
  }
  committed_ = true;
  RemoveQuietly(previous);
}

std::optional<fs::path> RecoverLeftOverOutput(const fs::path& target) {
  std::error_code error;
  if (fs::exists(fs::symlink_status(target, error))) return std::nullopt;
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".old-";
  std::optional<fs::path> newest;
  fs::file_time_type newest_time{};
  for (fs::directory_iterator it(parent, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::error_code time_error;
    const fs::file_time_type time = fs::last_write_time(it->path(), time_error);
    if (time_error) continue;
    if (!newest || time > newest_time) {
      newest = it->path();
      newest_time = time;
    }
  }
  if (!newest) return std::nullopt;
  fs::rename(*newest, target, error);
  if (error) return std::nullopt;
  return newest;
}

}  // namespace viewseq
