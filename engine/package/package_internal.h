#pragma once

#include <filesystem>
#include <string>

// Helpers shared by the package module's files. Private to engine/package.
namespace viewseq::package_internal {

// A fresh folder under the system temporary directory, removed with everything in it when
// the object is destroyed. Throws IoError when it cannot be created.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& tag);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace viewseq::package_internal
