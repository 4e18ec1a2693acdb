#pragma once
// The part of the RGB (cam0) image that the TIR camera (cam3) also sees. The TIR's 45 deg field
// of view covers only the middle of the RGB image, so a spread measure over the whole RGB image
// can never be met by any matcher; match-eval measures the spread over this box instead.
#include <opencv2/core.hpp>

#include "core/geometry/calibration.hpp"

namespace vti::matching {

/// Bounding box (cam0 pixels) of the cam0 pixels whose viewing ray, at Z-depth `depth_m` along
/// cam0's axis, lands inside cam3's image. Pixels are sampled every `step_px`. The box moves
/// with depth along the baseline (by the disparity change), so pick the depth the priors live
/// at. Empty when the cameras share nothing at that depth.
cv::Rect2d shared_region_rgb(const CameraCalibration& cam0, const CameraCalibration& cam3, double depth_m,
                             int step_px = 2);

/// Index of the cell of a g x g grid over `region` that holds `uv` (points outside the region
/// count in the nearest border cell); the whole image when `region` is empty.
int spread_cell(const Vec2& uv, const cv::Rect2d& region, int image_width, int image_height, int g);

}  // namespace vti::matching
