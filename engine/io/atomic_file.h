#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace viewseq {

// Writes `bytes` to `path` atomically: the data goes to a temporary file beside the target
// (same folder, so the rename cannot cross file systems), is flushed, and is renamed over the
// target. Readers see either the old file or the complete new one, never a partial write.
// Creates missing parent folders. Throws IoError naming the path on failure, in which case
// the target is left as it was and the temporary file is removed.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::vector<unsigned char>& bytes);

// What an atomic write does when the target exists.
enum class ExistingTarget {
  kReplace,  // renamed over
  kKeep,     // never replaced, not even when it appears while the file is written: IoError
};

// For writers that need a file name (cv::imwrite, libzip): calls `write(temporary_path)`
// (a name beside `path` with the same extension, e.g. `out.tmp-1f3a...png`),
// then renames the temporary file over `path`. If `write` throws or leaves no file, the
// temporary file is removed, the target is untouched and the exception propagates (an
// IoError when no file was written). With ExistingTarget::kKeep the temporary file is
// hard-linked to `path` instead, which fails when `path` exists (IoError "file exists");
// file systems without hard links fall back to a checked rename.
void WriteAtomicallyWith(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& write,
                         ExistingTarget existing = ExistingTarget::kReplace);

// Reads a whole file. Throws IoError naming the path when it cannot be read.
std::string ReadFileToString(const std::filesystem::path& path);

// A path beside `path` that does not exist yet: `<path>.<tag>-<random hex>`.
std::filesystem::path UniqueSiblingPath(const std::filesystem::path& path, const std::string& tag);

// Stages an output folder and moves it into place in one step, so that a failed or cancelled
// job leaves the previous output untouched:
//
//   AtomicDirectory out(map_dir);               // creates <map_dir>.partial-<random>
//   WriteSomething(out.staging() / "points.ply");
//   out.Commit();                               // replaces map_dir by the staged folder
//
// If destroyed without Commit() (an exception, a cancellation), the staging folder is removed.
// Not copyable; movable.
// When `target` is missing but a `<target>.old-*` left by an interrupted replacement exists
// (only file systems without RENAME_EXCHANGE get there), renames the newest one back to
// `target` and returns its former path. AtomicDirectory's constructor calls it.
std::optional<std::filesystem::path> RecoverLeftOverOutput(const std::filesystem::path& target);

class AtomicDirectory {
 public:
  // Creates the staging folder `<target>.partial-<random>` beside `target` (and the parent
  // folders), after putting back a `<target>.old-*` (RecoverLeftOverOutput). Throws IoError
  // when it cannot.
  explicit AtomicDirectory(std::filesystem::path target);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;
  AtomicDirectory(AtomicDirectory&& other) noexcept;
  AtomicDirectory& operator=(AtomicDirectory&& other) noexcept;

  // The folder to write into until Commit().
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  bool committed() const { return committed_; }

  // Moves the staged folder to the target in one step: an existing target (file or folder)
  // is exchanged with the staged folder by renameat2(RENAME_EXCHANGE) and then removed, so
  // the target is complete at every moment, even when the process is killed (what is left
  // then is a `<target>.partial-*` folder, always safe to delete when no job runs). On file
  // systems without RENAME_EXCHANGE the previous target is moved aside to `<target>.old-*`
  // first and restored on failure. Throws IoError on failure; calling it twice throws IoError.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace viewseq
