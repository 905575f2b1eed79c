#include "engine/io/image_size.h"

#include <array>
#include <cstdint>
#include <fstream>

namespace viewseq {
namespace {

std::uint32_t BigEndian(const unsigned char* bytes, int count) {
  std::uint32_t value = 0;
  for (int i = 0; i < count; ++i) value = (value << 8) | bytes[i];
  return value;
}

std::optional<cv::Size> Valid(std::uint32_t width, std::uint32_t height) {
  if (width == 0 || height == 0 || width > (1u << 30) || height > (1u << 30)) return std::nullopt;
  return cv::Size(static_cast<int>(width), static_cast<int>(height));
}

}  // namespace

std::optional<cv::Size> ReadImageSize(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const std::streamsize got = in.gcount();
  // PNG: signature, then the IHDR chunk with width and height (big endian).
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (got >= 24 && std::equal(kPng, kPng + 8, head.begin())) {
    if (head[12] != 'I' || head[13] != 'H' || head[14] != 'D' || head[15] != 'R') {
      return std::nullopt;
    }
    return Valid(BigEndian(&head[16], 4), BigEndian(&head[20], 4));
  }
  // JPEG: walk the marker segments to the first start-of-frame.
  if (got < 4 || head[0] != 0xff || head[1] != 0xd8) return std::nullopt;
  in.clear();
  in.seekg(2);
  for (int segments = 0; segments < 10000; ++segments) {
    unsigned char marker[2];
    if (!in.read(reinterpret_cast<char*>(marker), 2) || marker[0] != 0xff) return std::nullopt;
    while (marker[1] == 0xff) {  // fill bytes
      if (!in.read(reinterpret_cast<char*>(&marker[1]), 1)) return std::nullopt;
    }
    const unsigned char type = marker[1];
    if (type == 0xd8 || (type >= 0xd0 && type <= 0xd7) || type == 0x01) continue;
    if (type == 0xd9 || type == 0xda) return std::nullopt;  // end or scan before a frame
    unsigned char length_bytes[2];
    if (!in.read(reinterpret_cast<char*>(length_bytes), 2)) return std::nullopt;
    const std::uint32_t length = BigEndian(length_bytes, 2);
    if (length < 2) return std::nullopt;
    const bool start_of_frame =
        type >= 0xc0 && type <= 0xcf && type != 0xc4 && type != 0xc8 && type != 0xcc;
    if (start_of_frame) {
      unsigned char frame[5];
      if (length < 7 || !in.read(reinterpret_cast<char*>(frame), 5)) return std::nullopt;
      return Valid(BigEndian(&frame[3], 2), BigEndian(&frame[1], 2));
    }
    in.seekg(static_cast<std::streamoff>(length - 2), std::ios::cur);
  }
  return std::nullopt;
}

}  // namespace viewseq
