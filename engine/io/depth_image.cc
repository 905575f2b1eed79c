#include "engine/io/depth_image.h"

#include <memory>
#include <string>

#include <tiffio.h>

#include "engine/core/error.h"

namespace viewseq {
namespace {

struct TiffCloser {
  void operator()(TIFF* tiff) const { TIFFClose(tiff); }
};

constexpr int kRowsPerStrip = 16;
// Fastest deflate. One 1024x512 campus frame: level 1 285 KB in 12.8 ms, level 6 257 KB in
// 21.2 ms; cv::imwrite (uncompressed) 2099 KB in 6.0 ms.
constexpr int kDeflateLevel = 1;

}  // namespace

void WriteDepthImage(const std::filesystem::path& path, const cv::Mat& depth) {
  if (depth.empty() || depth.type() != CV_32FC1) {
    throw InputError(path.string(), 0, "depth",
                     "must be a non-empty 32-bit float single-channel image");
  }
  std::unique_ptr<TIFF, TiffCloser> tiff(TIFFOpen(path.c_str(), "w"));
  if (!tiff) throw IoError("cannot write '" + path.string() + "'");
  TIFF* t = tiff.get();
  const bool tags_ok = TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(depth.cols)) &&
                       TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(depth.rows)) &&
                       TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1) &&
                       TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 32) &&
                       TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP) &&
                       TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK) &&
                       TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
                       TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE) &&
                       TIFFSetField(t, TIFFTAG_PREDICTOR, PREDICTOR_FLOATINGPOINT) &&
                       TIFFSetField(t, TIFFTAG_ZIPQUALITY, kDeflateLevel) &&
                       TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, kRowsPerStrip);
  if (!tags_ok) throw IoError("cannot write '" + path.string() + "': TIFF tags refused");
  cv::Mat row;
  for (int y = 0; y < depth.rows; ++y) {
    // TIFFWriteScanline may modify the buffer (the predictor works in place): give it a copy.
    depth.row(y).copyTo(row);
    if (TIFFWriteScanline(t, row.ptr(), static_cast<uint32_t>(y), 0) < 0) {
      throw IoError("cannot write '" + path.string() + "': row " + std::to_string(y));
    }
  }
  if (!TIFFFlush(t)) throw IoError("cannot write '" + path.string() + "': flush failed");
}

}  // namespace viewseq
