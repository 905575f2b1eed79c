#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace viewseq {

// Writes a depth image (CV_32FC1, metres along the ray, +inf for sky) as a single-channel
// 32-bit float TIFF, lossless: deflate with the floating-point predictor. cv::imwrite writes
// float TIFFs uncompressed whatever it is told (2.1 MB per 1024x512 frame); this is 7 times
// smaller on rendered frames (285 KB). Any TIFF reader (cv::imread with IMREAD_UNCHANGED among
// them) reads it back bit for bit. Throws InputError for another image type, IoError when the
// file cannot be written.
void WriteDepthImage(const std::filesystem::path& path, const cv::Mat& depth);

}  // namespace viewseq
