#include "core/matching/stereo_rectifier.hpp"

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::matching {

StereoRectifier::StereoRectifier(const CameraCalibration& left, const CameraCalibration& right,
                                 const RectifyOptions& options)
    : left_(left),
      right_(right),
      T_l_r_(left.T_b_c.inverse() * right.T_b_c) {
  try {
    rect_ = StereoRectification::compute(left.model, left.T_b_c, right.model, right.T_b_c, options);
  } catch (const Error&) {
    // Cameras with different fields of view may have no box seen whole by both ("inner");
    // the union ("outer") always exists, and the matcher ignores the black borders.
    if (options.region != "inner") throw;
    RectifyOptions outer = options;
    outer.region = "outer";
    rect_ = StereoRectification::compute(left.model, left.T_b_c, right.model, right.T_b_c, outer);
  }
  for (int k = 0; k < 2; ++k) {
    const StereoSide side = k == 0 ? StereoSide::kLeft : StereoSide::kRight;
    valid_[k] = rect_.map_x(side) >= 0.f;
  }
}

cv::Mat StereoRectifier::rectify(StereoSide side, const cv::Mat& raw) const {
  const CameraCalibration& cam = side == StereoSide::kLeft ? left_ : right_;
  require(raw.cols == cam.model.width && raw.rows == cam.model.height,
          "image of " + cam.label + " is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
              ", the calibration says " + std::to_string(cam.model.width) + "x" + std::to_string(cam.model.height),
          {"", 0, "resolution"});
  // Gaussian prefilter against aliasing when the rectified frame is much coarser than the raw
  // image (e.g. a high-resolution RGB camera against the 640x512 TIR focal length).
  const double s = rect_.focal() / cam.model.fx;
  if (s < 0.75) {
    cv::Mat blurred;
    cv::GaussianBlur(raw, blurred, cv::Size(0, 0), 0.5 / s);
    return rect_.rectify_image(side, blurred);
  }
  return rect_.rectify_image(side, raw);
}

}  // namespace vti::matching
