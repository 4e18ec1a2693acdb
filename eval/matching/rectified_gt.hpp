#pragma once
// Ground truth in the matcher's rectified pair, for the figures that compare each candidate with
// the truth (bench_matcher gates): the GT disparity of an RGB-side candidate (from cam0's depth),
// of a TIR-side one (found along the rectified RGB row), and the descriptor similarity the
// search would have seen at the true disparity.
#include <opencv2/core.hpp>

#include "core/matching/cpu_matcher.hpp"
#include "core/matching/stereo_rectifier.hpp"

namespace vti::matching {

/// Ground truth for one rectified-left pixel: the cam0 pixel it comes from (uv_left) and where its
/// GT depth (`depth`: cam0 Z-depth, 0 = sky) puts it in the rectified right image (rect_right).
/// False without depth or when the point leaves the right camera; `right_border` < 0 skips the
/// right image-bounds check.
bool gt_rectified_match(const StereoRectifier& R, const SE3& T_r_l, const cv::Mat& depth, const Vec2& rect_left,
                        double right_border, Vec2* uv_left, Vec2* rect_right);

/// The GT disparity of every rectified-left pixel of a `size` image (CV_32F, NaN without GT).
cv::Mat gt_disparity_map(const StereoRectifier& R, const SE3& T_r_l, const cv::Mat& depth, cv::Size size);

/// The GT disparity of the rectified right (TIR) pixel (x_r, y), from the left disparity map
/// `dmap`: where x_l - d(x_l) crosses x_r along row y between two neighbours on one surface (their
/// GT within 1 px), interpolated, for x_l in [x_r + d_min, x_r + d_max]. Of several crossings the
/// nearest surface (largest disparity) is the one the right camera sees. NaN: none.
double gt_disparity_of_right_pixel(const cv::Mat& dmap, double x_r, int y, double d_min, double d_max);

/// Cosine similarity of the left descriptor at column x_l and the right one at x_r (row y,
/// sub-pixel columns, DenseDescriptor::extract_subpixel), i.e. 1 - the search's cost there. NaN
/// where either window is not wholly on image content (the matcher's own rule) or has no structure.
double similarity_at(const PreparedImage& left, const PreparedImage& right, double x_l, double x_r, int y);

}  // namespace vti::matching
