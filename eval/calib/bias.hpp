#pragma once
// Perspective bias of circle centres. A circle's image is (nearly) an ellipse whose centre of
// area is not the image of the circle's centre: under perspective the nearer half of the circle
// is magnified more, so the area centroid shifts towards it (by up to a few tenths of a pixel at
// 50 deg tilt and 0.5 m). The detector measures the area centroid. Given the current estimate of
// the camera (with its distortion) and the board pose, the bias is computed exactly by projecting
// the circle's rim and taking the centroid of the projected polygon:
//   bias = centroid(project(rim)) - project(centre),   corrected observation = measured - bias.
// Calibrating, correcting and recalibrating converges in two or three rounds because the bias
// depends only weakly on the estimate.
#include <vector>

#include "core/geometry/camera.hpp"
#include "core/io/calib_target.hpp"

namespace vti::calib {

/// Bias of every circle of the target seen by `model` at T_c_board (zero where a projection fails).
std::vector<Vec2> centre_bias(const CameraModel& model, const SE3& T_c_board, const io::CircleGridTarget& target);

}  // namespace vti::calib
