#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

// Small file helpers private to the recognition and localization modules (atomic writes are
// engine/io's WriteFileAtomically and WriteAtomicallyWith).
namespace viewseq::recognition_internal {

// Reads and parses a JSON file; throws InputError naming the file (missing, unreadable or
// not JSON, with the byte offset of the syntax error).
nlohmann::json ReadJson(const std::filesystem::path& path);

}  // namespace viewseq::recognition_internal
