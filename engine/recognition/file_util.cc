#include "engine/recognition/file_util.h"

#include <fstream>

#include "engine/core/error.h"
#include "engine/io/json_util.h"

namespace viewseq::recognition_internal {

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "file is missing or unreadable");
  in.close();
  // Syntax errors and numbers out of range name the file and the line.
  return ReadJsonFile(path);
}

}  // namespace viewseq::recognition_internal
