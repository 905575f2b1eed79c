#pragma once

#include <string>
#include <string_view>

namespace viewseq {

// The SHA-256 digest of `data` as 64 lowercase hexadecimal digits (OpenSSL libcrypto).
std::string Sha256Hex(std::string_view data);

// True when `text` is 64 lowercase hexadecimal digits.
bool IsSha256Hex(std::string_view text);

}  // namespace viewseq
