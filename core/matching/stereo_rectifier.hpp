#pragma once
// The cross-spectral pair cam0 (RGB, left) / cam3 (TIR, right), rectified with the Foundation's
// StereoRectification (core/geometry/rectify.hpp: different intrinsics and distortion, one
// shared pinhole, x along the baseline). This wrapper adds what matching needs on top: the
// raw<->rectified pixel maps under short names, f*B, and an anti-aliasing prefilter when the
// rectified frame samples a camera more coarsely than its raw image.
#include <opencv2/core.hpp>

#include "core/geometry/calibration.hpp"
#include "core/geometry/rectify.hpp"

namespace vti::matching {

class StereoRectifier {
 public:
  StereoRectifier() = default;
  /// `left` is the host camera (cam0). Default RectifyOptions: the smaller focal length, the
  /// common field of view ("inner"), falling back to the union ("outer") when the two cameras
  /// have no inner box in common (the generated rig's cam0/cam3, with a diagonal baseline).
  StereoRectifier(const CameraCalibration& left, const CameraCalibration& right, const RectifyOptions& options = {});

  const CameraModel& rectified() const { return rect_.rectified_camera(); }  ///< pinhole, no distortion
  double baseline_m() const { return rect_.baseline(); }
  double focal_px() const { return rect_.focal(); }
  /// f * B: disparity [px] = fB / depth [m] in the rectified frame.
  double fb() const { return rect_.focal() * rect_.baseline(); }

  /// Rotation from a raw camera frame into its rectified frame.
  Mat3 R_rl_l() const { return rect_.R_c_rc(StereoSide::kLeft).transpose(); }
  /// Right camera in the left camera frame (raw frames).
  const SE3& T_l_r() const { return T_l_r_; }

  /// CV_8U masks of the rectified frame: 255 where the camera's raw image covers the pixel. The
  /// rest is black fill; its border with the image is an edge that exists in neither scene.
  const cv::Mat& valid_left() const { return valid_[0]; }
  const cv::Mat& valid_right() const { return valid_[1]; }

  cv::Mat rectify_left(const cv::Mat& raw) const { return rectify(StereoSide::kLeft, raw); }
  cv::Mat rectify_right(const cv::Mat& raw) const { return rectify(StereoSide::kRight, raw); }

  /// Raw pixel -> rectified pixel; false when the pixel does not undistort.
  bool left_to_rect(const Vec2& uv, Vec2* uv_rect) const { return rect_.original_to_rectified(StereoSide::kLeft, uv, uv_rect); }
  bool right_to_rect(const Vec2& uv, Vec2* uv_rect) const { return rect_.original_to_rectified(StereoSide::kRight, uv, uv_rect); }
  /// Rectified pixel -> raw pixel; false if it projects behind the camera.
  bool rect_to_left(const Vec2& uv_rect, Vec2* uv) const { return rect_.rectified_to_original(StereoSide::kLeft, uv_rect, uv); }
  bool rect_to_right(const Vec2& uv_rect, Vec2* uv) const { return rect_.rectified_to_original(StereoSide::kRight, uv_rect, uv); }

  const CameraCalibration& left() const { return left_; }
  const CameraCalibration& right() const { return right_; }
  const StereoRectification& rectification() const { return rect_; }

 private:
  cv::Mat rectify(StereoSide side, const cv::Mat& raw) const;

  CameraCalibration left_, right_;
  StereoRectification rect_;
  SE3 T_l_r_;
  cv::Mat valid_[2];
};

}  // namespace vti::matching
