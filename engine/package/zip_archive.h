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

// Reads every entry of the zip at `path` with libzip's consistency check, verifying each
// entry's CRC while reading. Refuses (InputError naming the archive and the entry) unsafe
// names, duplicate names, directories with content, encrypted entries, entries whose size
// disagrees with the central directory, and entries larger than `max_entry_bytes`. Throws
// IoError when the file cannot be opened at all.
std::vector<ZipEntry> ReadZipArchive(const std::filesystem::path& path,
                                     const Progress& progress = {},
                                     std::uint64_t max_entry_bytes = 1ull << 30);

}  // namespace viewseq
