#pragma once
// Detection over a sequence, and the checks that the detected views can calibrate the rig.
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "core/io/calib_target.hpp"
#include "core/io/dataset.hpp"
#include "eval/calib/calib_options.hpp"
#include "eval/calib/types.hpp"

namespace vti::calib {

/// Detects the grid in every frame of each camera (frames matched by stamp to the first camera).
std::vector<CameraData> detect_views(const io::Dataset& dataset, const std::vector<std::string>& cameras,
                                     const std::vector<Distortion>& models, const io::CircleGridTarget& target,
                                     const CalibOptions& options, Logger& log, bool quiet);

/// Board tilt of a detection from its homography, with a nominal pinhole (focal 0.9 * width, centred
/// principal point): a board parallel to the image plane reads as 0 whatever the real focal length.
double homography_tilt_deg(const std::vector<Vec2>& centres, const io::CircleGridTarget& target, int width, int height);

/// Throws vti::Error with one line naming the camera and what is missing: too few views, no tilted
/// view, too few views shared with the reference camera (the first).
void check_views(const std::vector<CameraData>& cams, const CalibOptions& options, const std::string& sequence);

}  // namespace vti::calib
