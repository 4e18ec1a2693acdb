#pragma once
// Resamples a distorted image into an ideal pinhole image with the same fx, fy, cx, cy, so that
// all photometric code works with a plain pinhole model (as DSO does after its undistorter).
#include <opencv2/core.hpp>

#include "core/geometry/camera.hpp"

namespace vti::photometric {

class Undistorter {
 public:
  Undistorter() = default;
  explicit Undistorter(const CameraModel& distorted);
  /// Bilinear remap of a single-channel float image (identity copy when there is no distortion).
  cv::Mat apply(const cv::Mat& img_f32) const;
  /// The pinhole model of the output images.
  const CameraModel& pinhole() const { return pinhole_; }
  /// A raw (distorted) pixel's position in the output image; false where the distortion model
  /// does not invert.
  bool to_pinhole(const Vec2& raw_px, Vec2* pinhole_px) const;
  /// The raw (distorted) image position of a pinhole pixel: where apply() samples it.
  Vec2 distorted_pixel(const Vec2& uv) const;

 private:
  CameraModel pinhole_, distorted_;
  cv::Mat map_x_, map_y_;
  bool identity_ = true;
};

}  // namespace vti::photometric
