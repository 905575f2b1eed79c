#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

// Small file helpers private to the recognition and localization modules.
namespace viewseq::recognition_internal {

// Calls write(temporary) for a temporary path beside `path`, then renames it over `path`.
// On failure the temporary is removed, `path` is untouched and IoError is thrown.
void WriteAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write);
void WriteTextAtomically(const std::filesystem::path& path, const std::string& text);
// Reads and parses a JSON file; throws InputError naming the file (missing, unreadable or
// not JSON, with the byte offset of the syntax error).
nlohmann::json ReadJson(const std::filesystem::path& path);

}  // namespace viewseq::recognition_internal
