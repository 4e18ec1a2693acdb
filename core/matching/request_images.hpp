#pragma once
// Reading a generated or recorded frame into the matcher's 8-bit inputs (MatchRequest): RGB as
// grey, thermal through Fieldscale. One place, so that match-eval and bench_matcher feed the
// matcher the same images.
#include <opencv2/core.hpp>
#include <string>

#include "core/geometry/calibration.hpp"
#include "core/thermal/fieldscale.hpp"

namespace vti::matching {

/// An RGB (or grey) image file as CV_8UC1 grey; 16-bit files are scaled down to 8 bits.
cv::Mat read_grey_8u(const std::string& path);

/// A camera's frame as the matcher sees it: thermal counts through `fieldscale` (one Fieldscale
/// per stream: it keeps the stream's state), an RGB camera's frame as grey.
cv::Mat read_matcher_image(const std::string& path, Modality modality, thermal::Fieldscale& fieldscale);

}  // namespace vti::matching
