#pragma once

#include <filesystem>
#include <optional>

#include <opencv2/core.hpp>

namespace viewseq {

// The pixel size of a PNG or JPEG image from its header, without decoding it (a scene of
// thousands of images is opened in milliseconds). nullopt when the file is neither or its
// header is unreadable; the decoder reports those when the image is used.
std::optional<cv::Size> ReadImageSize(const std::filesystem::path& path);

}  // namespace viewseq
