#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/progress.h"

namespace viewseq {

// One file inside a zip archive: a relative name with forward slashes and its bytes.
struct ZipEntry {
  std::string name;
  std::string data;
};

// True when `name` is a safe relative entry name: not empty, no leading '/', no drive letter,
// no backslash, no NUL, no empty, "." or ".." component. Names that fail would let an
// extractor write outside its folder (zip slip).
bool IsSafeArchiveEntryName(std::string_view name);

// Throws InputError(archive, 0, name, ...) saying why `name` is not a safe entry name.
void CheckArchiveEntryName(const std::string& archive, std::string_view name);

// Writes `entries` (in this order, deflated) to a new zip at `path`. The archive is built in a
// temporary file beside `path` and renamed into place, so a failed or cancelled write leaves
// `path` as it was and no temporary file behind. Refuses to replace an existing file unless
// `overwrite`. Throws IoError (cannot write, exists), InputError (unsafe or duplicate name)
// or CancelledError.
void WriteZipArchive(const std::filesystem::path& path, const std::vector<ZipEntry>& entries,
                     bool overwrite, const Progress& progress = {});

// What a zip may make the reader take, checked against the central directory before any
// entry is inflated (a few kilobytes of zip can declare gigabytes of zeros).
struct ZipReadLimits {
  std::uint64_t max_entries = 100000;          // entries in the archive
  std::uint64_t max_entry_bytes = 1ull << 30;  // inflated size of one entry
  std::uint64_t max_total_bytes = 2ull << 30;  // inflated size of all entries together
};

// A zip opened for reading with libzip's consistency check. The constructor lists the
// central directory and refuses (InputError naming the archive and the entry) too many
// entries, unsafe names, duplicate names, directories with content, encrypted entries and
// declared sizes above the limits, all before inflating anything. Throws IoError when the
// file cannot be opened at all.
class ZipReader {
 public:
  struct Entry {
    std::string name;
    std::uint64_t size = 0;  // inflated size declared by the central directory
    std::uint64_t index = 0;
    bool is_directory() const { return !name.empty() && name.back() == '/'; }
  };

  explicit ZipReader(const std::filesystem::path& path, ZipReadLimits limits = {});
  ~ZipReader();
  ZipReader(const ZipReader&) = delete;
  ZipReader& operator=(const ZipReader&) = delete;

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* Find(const std::string& name) const;
  // Inflates one entry, streaming (memory grows with what really inflates, never beyond
  // the declared size) and verifying its CRC. InputError when it is corrupted or its size
  // disagrees with the central directory.
  std::string Read(const Entry& entry) const;

 private:
  std::string file_;
  void* archive_ = nullptr;  // zip_t
  std::vector<Entry> entries_;
};

// Reads every entry of the zip at `path` (ZipReader, then Read of each file entry).
std::vector<ZipEntry> ReadZipArchive(const std::filesystem::path& path,
                                     const Progress& progress = {}, ZipReadLimits limits = {});

}  // namespace viewseq
