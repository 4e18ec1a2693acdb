#pragma once
// Circle-grid detection in one image: OpenCV's findCirclesGrid (asymmetric) on the 8-bit image
// (RGB as grey; TIR through Fieldscale, inverted so the warm circles are dark blobs), an
// ordering check by a homography fit, then each centre refined to the intensity-weighted
// centroid of its circle (raw grey / raw 14-bit counts, local background subtracted). The
// centroid is the centre of the projected circle's area, which is not the projected centre of
// the circle: bias.hpp corrects that once the camera is known.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/calibration.hpp"
#include "core/io/calib_target.hpp"
#include "eval/calib/calib_options.hpp"

namespace vti::calib {

struct Detection {
  std::vector<Vec2> centres;  ///< in target point order (row-major), pixels
  double fit_rms_px = 0;      ///< homography fit of the blob centres
};

/// The grid, or nullopt with *why set ("grid not found", "homography fit 4.1 px > 3 px", ...).
std::optional<Detection> detect_grid(const cv::Mat& image, Modality modality, const io::CircleGridTarget& target,
                                     const CalibOptions& options, std::string* why);

/// The 8-bit image the detector sees (also drawn in the epipolar figure).
cv::Mat detector_image(const cv::Mat& image, Modality modality);

}  // namespace vti::calib
