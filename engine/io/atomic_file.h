#pragma once

#include <filesystem>
#include <functional>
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

// For writers that need a file name (cv::imwrite, libzip): calls `write(temporary_path)`
// (a name beside `path` with the same extension, e.g. `out.tmp-1f3a...png`),
// then renames the temporary file over `path`. If `write` throws or leaves no file, the
// temporary file is removed, the target is untouched and the exception propagates (an
// IoError when no file was written).
void WriteAtomicallyWith(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& write);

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
class AtomicDirectory {
 public:
  // Creates the staging folder `<target>.partial-<random>` beside `target` (and the parent
  // folders). Throws IoError when it cannot.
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

  // Moves the staged folder to the target. An existing target (file or folder) is first moved
  // aside and removed only after the rename succeeded, so that on failure it is restored.
  // Throws IoError on failure; calling it twice throws IoError.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace viewseq
