#include "engine/package/zip_archive.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>
#include <system_error>

#include <zip.h>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace viewseq {
namespace {

std::string ZipErrorText(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

std::string ArchiveErrorText(zip_t* archive) { return zip_error_strerror(zip_get_error(archive)); }

struct ProgressState {
  const Progress* progress = nullptr;
  bool cancelled = false;
};

void OnZipProgress(zip_t*, double fraction, void* user) {
  auto* state = static_cast<ProgressState*>(user);
  if (state->progress->IsCancelled()) {
    state->cancelled = true;
    return;
  }
  try {
    state->progress->Update(fraction, "writing package");
  } catch (const CancelledError&) {
    state->cancelled = true;
  }
}

int OnZipCancel(zip_t*, void* user) {
  auto* state = static_cast<ProgressState*>(user);
  if (state->progress->IsCancelled()) state->cancelled = true;
  return state->cancelled ? 1 : 0;
}

// Deflating already-compressed images gains nothing; store them.
bool IsCompressedFormat(const std::string& name) {
  auto ends_with = [&](std::string_view suffix) {
    return name.size() >= suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends_with(".png") || ends_with(".jpg") || ends_with(".jpeg");
}

}  // namespace

bool IsSafeArchiveEntryName(std::string_view name) {
  if (name.empty() || name.front() == '/') return false;
  if (name.size() >= 2 && name[1] == ':') return false;  // C:..., a drive letter
  for (char c : name) {
    if (c == '\\' || c == '\0') return false;
  }
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string_view::npos) end = name.size();
    const std::string_view part = name.substr(start, end - start);
    // A trailing '/' marks a directory entry; every other empty part is suspicious.
    if (part.empty() && end != name.size()) return false;
    if (part == "." || part == "..") return false;
    start = end + 1;
  }
  return true;
}

void CheckArchiveEntryName(const std::string& archive, std::string_view name) {
  if (IsSafeArchiveEntryName(name)) return;
  std::string why;
  if (name.empty()) {
    why = "empty entry name";
  } else if (name.front() == '/' || (name.size() >= 2 && name[1] == ':')) {
    why = "absolute path in entry name (refused: it would extract outside the package folder)";
  } else if (name.find('\\') != std::string_view::npos ||
             name.find('\0') != std::string_view::npos) {
    why = "backslash or NUL in entry name";
  } else {
    why = "'..', '.' or empty component in entry name (refused: zip slip)";
  }
  throw InputError(archive, 0, std::string(name), why);
}

void WriteZipArchive(const std::filesystem::path& path, const std::vector<ZipEntry>& entries,
                     bool overwrite, const Progress& progress) {
  std::set<std::string> names;
  for (const ZipEntry& entry : entries) {
    CheckArchiveEntryName(path.string(), entry.name);
    if (!names.insert(entry.name).second) {
      throw InputError(path.string(), 0, entry.name, "duplicate entry name");
    }
  }
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec)) {
    throw IoError(path.string() + ": file exists (use force to replace it)");
  }
  if (!path.parent_path().empty() && !std::filesystem::is_directory(path.parent_path(), ec)) {
    throw IoError(path.string() + ": folder " + path.parent_path().string() + " does not exist");
  }
  progress.ThrowIfCancelled();

  // The archive is written to a temporary file that engine/io moves into place.
  const auto write = [&](const std::filesystem::path& temporary) {
    int error_code = 0;
    zip_t* archive = zip_open(temporary.c_str(), ZIP_CREATE | ZIP_EXCL, &error_code);
    if (!archive) {
      throw IoError(temporary.string() + ": cannot create: " + ZipErrorText(error_code));
    }
    auto fail = [&](const std::string& message) {
      zip_discard(archive);
      throw IoError(path.string() + ": " + message);
    };
    for (const ZipEntry& entry : entries) {
      zip_source_t* source = zip_source_buffer(archive, entry.data.data(), entry.data.size(), 0);
      if (!source) fail("cannot add " + entry.name + ": " + ArchiveErrorText(archive));
      const zip_int64_t index =
          zip_file_add(archive, entry.name.c_str(), source, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
      if (index < 0) {
        zip_source_free(source);
        fail("cannot add " + entry.name + ": " + ArchiveErrorText(archive));
      }
      const zip_int32_t method = IsCompressedFormat(entry.name) ? ZIP_CM_STORE : ZIP_CM_DEFLATE;
      if (zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), method, 0) != 0) {
        fail("cannot set compression of " + entry.name + ": " + ArchiveErrorText(archive));
      }
    }
    ProgressState state{&progress, false};
    zip_register_progress_callback_with_state(archive, 0.02, OnZipProgress, nullptr, &state);
    zip_register_cancel_callback_with_state(archive, OnZipCancel, nullptr, &state);
    if (zip_close(archive) != 0) {
      const std::string message = ArchiveErrorText(archive);
      zip_discard(archive);
      if (state.cancelled) throw CancelledError();
      throw IoError(path.string() + ": cannot write: " + message);
    }
    if (state.cancelled || progress.IsCancelled()) throw CancelledError();
  };
  WriteAtomicallyWith(path, write, overwrite ? ExistingTarget::kReplace : ExistingTarget::kKeep);
}

ZipReader::ZipReader(const std::filesystem::path& path, ZipReadLimits limits)
    : file_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(file_ + ": no such file");
  int error_code = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &error_code);
  if (!archive) {
    std::string why = ZipErrorText(error_code);
    if (error_code == ZIP_ER_NOZIP || error_code == ZIP_ER_INCONS) {
      why += " (the file is not a zip archive, or it is truncated or corrupted)";
    }
    // libzip's name for two central-directory entries with one name.
    if (error_code == ZIP_ER_EXISTS) why = "two entries have the same name (duplicate entry name)";
    throw InputError(file_, 0, "zip", why);
  }
  archive_ = archive;
  try {
    const zip_int64_t count = zip_get_num_entries(archive, 0);
    if (count < 0 || static_cast<std::uint64_t>(count) > limits.max_entries) {
      throw InputError(file_, 0, "zip",
                       "has " + std::to_string(count) + " entries, more than the " +
                           std::to_string(limits.max_entries) + " a package may have");
    }
    std::set<std::string> names;
    std::uint64_t total = 0;
    for (zip_int64_t i = 0; i < count; ++i) {
      const auto index = static_cast<zip_uint64_t>(i);
      zip_stat_t stat;
      zip_stat_init(&stat);
      if (zip_stat_index(archive, index, ZIP_FL_ENC_RAW, &stat) != 0 ||
          !(stat.valid & ZIP_STAT_NAME) || !(stat.valid & ZIP_STAT_SIZE)) {
        throw InputError(file_, 0, "entry " + std::to_string(i),
                         "cannot read entry header: " + ArchiveErrorText(archive));
      }
      Entry entry{stat.name, stat.size, index};
      CheckArchiveEntryName(file_, entry.name);
      if (!names.insert(entry.name).second) {
        throw InputError(file_, 0, entry.name, "duplicate entry name");
      }
      if ((stat.valid & ZIP_STAT_ENCRYPTION_METHOD) && stat.encryption_method != ZIP_EM_NONE) {
        throw InputError(file_, 0, entry.name, "encrypted entries are not supported");
      }
      if (entry.is_directory() && entry.size != 0) {
        throw InputError(file_, 0, entry.name, "directory entry with content");
      }
      if (entry.size > limits.max_entry_bytes) {
        throw InputError(file_, 0, entry.name,
                         "entry of " + std::to_string(entry.size) + " bytes exceeds the limit of " +
                             std::to_string(limits.max_entry_bytes) + " bytes");
      }
      total += entry.size;
      if (total > limits.max_total_bytes) {
        throw InputError(file_, 0, entry.name,
                         "the entries inflate to more than the limit of " +
                             std::to_string(limits.max_total_bytes) + " bytes together");
      }
      entries_.push_back(std::move(entry));
    }
  } catch (...) {
    zip_discard(archive);
    archive_ = nullptr;
    throw;
  }
}

ZipReader::~ZipReader() {
  if (archive_) zip_discard(static_cast<zip_t*>(archive_));
}

const ZipReader::Entry* ZipReader::Find(const std::string& name) const {
  for (const Entry& entry : entries_) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

std::string ZipReader::Read(const Entry& entry) const {
  zip_t* archive = static_cast<zip_t*>(archive_);
  zip_file_t* handle = zip_fopen_index(archive, entry.index, 0);
  if (!handle) {
    throw InputError(file_, 0, entry.name, "cannot open entry: " + ArchiveErrorText(archive));
  }
  std::string data;
  // Grows with what really inflates; the declared size only bounds it.
  data.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(entry.size, 1u << 20)));
  char buffer[1 << 16];
  bool failed = false;
  while (true) {
    const zip_int64_t n = zip_fread(handle, buffer, sizeof buffer);
    if (n < 0) {
      failed = true;
      break;
    }
    if (n == 0) break;
    if (data.size() + static_cast<std::uint64_t>(n) > entry.size) {
      failed = true;
      break;
    }
    data.append(buffer, static_cast<std::size_t>(n));
  }
  std::string error;
  if (failed) error = zip_error_strerror(zip_file_get_error(handle));
  zip_fclose(handle);
  if (failed || data.size() != entry.size) {
    throw InputError(file_, 0, entry.name,
                     "entry is corrupted (" + (failed ? error : std::string("short")) + "; " +
                         std::to_string(data.size()) + " of " + std::to_string(entry.size) +
                         " bytes read)");
  }
  return data;
}

std::vector<ZipEntry> ReadZipArchive(const std::filesystem::path& path, const Progress& progress,
                                     ZipReadLimits limits) {
  const ZipReader reader(path, limits);
  std::vector<ZipEntry> entries;
  const std::size_t count = reader.entries().size();
  for (std::size_t i = 0; i < count; ++i) {
    progress.Update(static_cast<double>(i) / static_cast<double>(count), "reading package");
    const ZipReader::Entry& entry = reader.entries()[i];
    if (entry.is_directory()) continue;
    entries.push_back({entry.name, reader.Read(entry)});
  }
  progress.Update(1.0, "reading package");
  return entries;
}

}  // namespace viewseq
