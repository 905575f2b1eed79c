// Shared by the libFuzzer harnesses of tests/fuzz: each feeds the fuzzer's bytes to one reader
// the way a user's file reaches it. A reader may refuse the input with a viewseq::Error (that
// is the expected answer to garbage); anything else is a finding: a crash, a sanitizer report,
// a leak, or another exception escaping the reader (a raw library error without the file
// named), which aborts so that libFuzzer keeps the input.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "engine/core/error.h"

namespace viewseq::fuzz {

// A folder of this process under the temporary folder, made once.
inline const std::filesystem::path& Scratch() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path f =
        std::filesystem::temp_directory_path() / ("viewseq_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

// Writes `data` to `Scratch() / name` (replacing it) and returns the path.
inline std::filesystem::path WriteInput(std::string_view data, const std::string& name) {
  const std::filesystem::path path = Scratch() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  return path;
}

// Runs `read`; a viewseq::Error is a refusal, any other exception a finding.
template <typename Read>
int Guard(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: a non-viewseq exception escaped the reader: %s\n", e.what());
    std::abort();
  }
  return 0;
}

// `data` cut at the first `count - 1` occurrences of `separator`: always `count` parts (the
// missing ones empty), so that one fuzzer input can stand for several files.
// Writing what was just read and reading it back must not fail: a refusal there is a finding
// (the input was accepted, so what the writer makes of it must be accepted too).
template <typename Step>
auto MustNotFail(Step&& step, const char* what) {
  try {
    return step();
  } catch (const viewseq::Error& e) {
    std::fprintf(stderr, "finding: %s failed on what was just read: %s\n", what, e.what());
    std::abort();
  }
}

inline std::vector<std::string> Split(std::string_view data, std::string_view separator,
                                      std::size_t count) {
  std::vector<std::string> parts;
  while (parts.size() + 1 < count) {
    const std::size_t at = data.find(separator);
    if (at == std::string_view::npos) break;
    parts.emplace_back(data.substr(0, at));
    data.remove_prefix(at + separator.size());
  }
  parts.emplace_back(data);
  parts.resize(count);
  return parts;
}

inline std::string_view Bytes(const std::uint8_t* data, std::size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

}  // namespace viewseq::fuzz
