#pragma once
// The map's PNG: a top view and an oblique view side by side, points coloured by temperature
// (or counts) with a colour bar, the estimated trajectory and, when given, the ground truth.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval/map/map_data.hpp"

namespace vti::map {

struct RenderInput {
  std::vector<ColouredPoint> points;
  bool calibrated = false;           ///< temperatures (colour bar in degrees C), else counts
  bool by_rgb = false;               ///< points in their own colour (no colour bar) instead
  std::vector<Vec3> trajectory;      ///< estimated positions
  std::vector<Vec3> truth;           ///< ground-truth positions in the estimate's world; may be empty
  std::string title;
};

/// BGR image `width` wide. Throws vti::Error when there is nothing to draw.
cv::Mat render_views(const RenderInput& in, int width);

}  // namespace vti::map
