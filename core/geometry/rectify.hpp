#pragma once
// Stereo rectification of an arbitrary calibrated pair, including pairs with different
// intrinsics, resolutions and distortion models (RGB cam0 with TIR cam3).
//
// Both cameras are rotated (about their own centres) into a common orientation whose x axis is
// the baseline (Bouguet's construction: the new z is the mean of the two optical axes made
// orthogonal to the baseline), and both are re-imaged by one shared distortion-free pinhole.
// In the rectified frames a point X = (x, y, z) in the left rectified frame projects to the same
// row in both images, with disparity d = u_l - u_r = f * B / z, so inverse depth is d / (f * B).
//
// The remap maps are computed with our own camera models (camera.hpp), not OpenCV's
// initUndistortRectifyMap, so that equidistant/radtan behave exactly like the estimator's.
#include <opencv2/core.hpp>
#include <string>

#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"

namespace vti {

struct RectifyOptions {
  /// How the shared focal length is chosen from the two cameras' focal lengths (fx, fy of both):
  /// "min" keeps the coarser camera's sampling (the finer image is downsampled), "max" the
  /// finer one's, "mean" the average, "left"/"right" one camera's mean of fx and fy.
  std::string focal_policy = "min";
  /// An explicit rectified focal length in pixels; overrides focal_policy when > 0.
  double focal = 0.0;
  /// "inner": the rectified image covers only what both cameras see through their whole image
  /// height and width (no black borders, like alpha = 0); "outer": it covers the union of both
  /// cameras' fields of view (every original pixel is kept, like alpha = 1).
  std::string region = "inner";
  /// Upper bound on each rectified side relative to the larger input side, against blow-ups
  /// from wide-angle borders.
  double max_size_factor = 2.0;

  template <class V>
  void visit(V& v) {
    v.choice("focal_policy", focal_policy, "shared rectified focal from the two cameras",
             {"min", "max", "mean", "left", "right"});
    v.field("focal", focal, "explicit rectified focal [px]; 0 = use focal_policy", 0.0, 1e5);
    v.choice("region", region, "rectified image covers the common field of view or the union", {"inner", "outer"});
    v.field("max_size_factor", max_size_factor, "cap on rectified size relative to the input", 0.5, 8.0);
  }
};

enum class StereoSide { kLeft = 0, kRight = 1 };

class StereoRectification {
 public:
  /// `T_b_cl`, `T_b_cr`: the left and right cameras in the body frame. "Left" is the camera the
  /// baseline starts from; the right camera should lie roughly along +x of the left one (then
  /// disparities are positive). Throws vti::Error when the cameras coincide or share no view.
  static StereoRectification compute(const CameraModel& cam_l, const SE3& T_b_cl, const CameraModel& cam_r,
                                      const SE3& T_b_cr, const RectifyOptions& options = {});

  /// The shared distortion-free pinhole of both rectified images (fx = fy = focal()).
  const CameraModel& rectified_camera() const { return rect_; }
  double focal() const { return rect_.fx; }
  /// Distance between the two optical centres [m].
  double baseline() const { return baseline_; }
  /// Rotation from the rectified frame of `side` into its original camera frame.
  const Mat3& R_c_rc(StereoSide side) const { return R_c_rc_[static_cast<int>(side)]; }
  /// Pose of the rectified camera `side` in the body frame (same centre, rectified orientation).
  SE3 T_b_rc(StereoSide side) const;
  /// Right rectified camera in the left rectified frame: pure translation (baseline, 0, 0).
  SE3 T_rl_rr() const { return SE3(Quat::Identity(), Vec3(baseline_, 0, 0)); }
  const CameraModel& original_camera(StereoSide side) const { return cam_[static_cast<int>(side)]; }

  /// Original (distorted) pixel -> rectified pixel. False if the ray leaves the rectified camera.
  bool original_to_rectified(StereoSide side, const Vec2& uv, Vec2* uv_rect) const;
  /// Rectified pixel -> original (distorted) pixel. False if it falls behind the original camera.
  bool rectified_to_original(StereoSide side, const Vec2& uv_rect, Vec2* uv) const;

  /// CV_32FC1 maps of the rectified size for cv::remap: rectified(v, u) = original(map_y, map_x).
  /// Pixels that fall outside the original image hold -1.
  const cv::Mat& map_x(StereoSide side) const { return map_x_[static_cast<int>(side)]; }
  const cv::Mat& map_y(StereoSide side) const { return map_y_[static_cast<int>(side)]; }
  /// Resamples an original image of `side` into the rectified image (bilinear, black outside).
  cv::Mat rectify_image(StereoSide side, const cv::Mat& image) const;

  /// Inverse depth in the left rectified frame from a disparity d = u_l - u_r [px].
  double inverse_depth_from_disparity(double disparity) const { return disparity / (focal() * baseline_); }

 private:
  void build_maps();

  CameraModel cam_[2];
  SE3 T_b_c_[2];
  Mat3 R_c_rc_[2];
  CameraModel rect_;
  double baseline_ = 0;
  cv::Mat map_x_[2], map_y_[2];
};

}  // namespace vti
