#pragma once
// Image files. PNG depth is decided by the file's content (the real thermal frames in
// ../shared/data are PNGs named .tiff), never by the extension.
#include <opencv2/core.hpp>
#include <string>

namespace vti::io {

struct ImageExpectation {
  int width = 0, height = 0;  ///< 0 = any
  int depth = -1;             ///< CV_8U or CV_16U; -1 = any
  int channels = 0;           ///< 0 = any
};

/// Reads PNG/JPEG/TIFF unchanged (8- or 16-bit, 1 or 3 channels). Missing file, undecodable
/// content, or a mismatch with `expect` is a vti::Error naming the file and what differs.
cv::Mat read_image(const std::string& path, const ImageExpectation& expect = {});

/// Reads one channel at the file's bit depth, as a camera driver set to grey delivers it: colour
/// is converted as cv::cvtColor(COLOR_BGR2GRAY) converts it (for 8-bit PNGs while decoding,
/// without a colour image in between). `expect` applies to the file (as for read_grey_float).
/// Errors as read_image.
cv::Mat read_grey_image(const std::string& path, const ImageExpectation& expect = {});

/// Reads and converts to single-channel float: 8-bit colour -> grey; 16-bit kept as counts.
cv::Mat read_grey_float(const std::string& path, const ImageExpectation& expect = {});

/// Writes a PNG (8- or 16-bit). `compression` 0..9; low levels are much faster for noisy images.
/// kPngFast (-1): the fastest encoding that still compresses (one "sub" filter, Huffman-only
/// deflate) for bulk output such as synthetic sequences; any PNG reader reads it.
constexpr int kPngFast = -1;
void write_png(const std::string& path, const cv::Mat& image, int compression = 1);

/// Single-channel float32 OpenEXR ("Z" channel), e.g. metric depth. Errors name the file.
void write_exr_depth(const std::string& path, const cv::Mat& depth_f32);
cv::Mat read_exr_depth(const std::string& path);

}  // namespace vti::io
