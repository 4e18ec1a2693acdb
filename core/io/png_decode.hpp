#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace vti::io {

/// Decodes the PNGs cameras and the sequence generator write: 8- or 16-bit grey, RGB or RGBA,
/// not interlaced, with no chunks that change the samples' meaning (palette, transparency,
/// significant bits, gamma). Inflating with libdeflate instead of libpng's zlib halves the time
/// the camera driver spends per frame, which real-time runs share with the estimator.
///
/// The result equals cv::imdecode(bytes, IMREAD_UNCHANGED) bit for bit (BGR order, 16-bit samples
/// in host order), except that RGBA comes back as BGR (read_image drops alpha anyway).
/// Returns nullopt for any other PNG and for any stream it cannot verify (bad chunk CRC, bad
/// zlib data or checksum, a sample count that does not match the header), so that the caller
/// hands those bytes to OpenCV and keeps OpenCV's verdict on them.
/// With `to_grey`, 8-bit RGB/RGBA comes back as one grey channel, the value
/// cv::cvtColor(COLOR_BGR2GRAY) gives (ITU-R 601 weights in 15-bit fixed point), converted while
/// the rows are stored, so the colour image is never written out; grey and 16-bit files are
/// returned as without it (16-bit colour stays colour: the caller converts).
std::optional<cv::Mat> decode_png_fast(const std::vector<unsigned char>& bytes, bool to_grey = false);

}  // namespace vti::io
