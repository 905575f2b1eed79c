#include "engine/recognition/file_util.h"

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <system_error>

#include "engine/core/error.h"
#include "engine/io/json_util.h"

namespace viewseq::recognition_internal {

void WriteAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write) {
  static std::atomic<unsigned long long> counter{0};
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(stamp) + "-" + std::to_string(counter++);
  try {
    write(tmp);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  if (!std::filesystem::exists(tmp)) throw IoError("could not write " + path.string());
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError("could not rename a temporary file to " + path.string() + ": " + ec.message());
  }
}

void WriteTextAtomically(const std::filesystem::path& path, const std::string& text) {
  WriteAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw IoError("could not write " + tmp.string());
  });
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "file is missing or unreadable");
  in.close();
  // Syntax errors and numbers out of range name the file and the line.
  return ReadJsonFile(path);
}

}  // namespace viewseq::recognition_internal
