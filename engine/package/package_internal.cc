#include "engine/package/package_internal.h"

#include <cstdlib>
#include <system_error>

#include "engine/core/error.h"

namespace viewseq::package_internal {

TemporaryFolder::TemporaryFolder(const std::string& tag) {
  std::error_code ec;
  const std::filesystem::path base = std::filesystem::temp_directory_path(ec);
  if (ec) throw IoError("no temporary directory: " + ec.message());
  std::string pattern = (base / ("viewseq-" + tag + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw IoError("cannot create a folder in " + base.string());
  path_ = pattern;
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace viewseq::package_internal
