#pragma once
// Scoring of triangulated priors against a ground-truth Z-depth map of cam0 (the part of
// `vti match-eval` that a test can feed with exact correspondences). Kept separate from the
// sequence walking so that the evaluation itself is tested end to end.
#include <opencv2/core.hpp>
#include <vector>

#include "core/geometry/camera.hpp"
#include "core/matching/types.hpp"

namespace vti::matching {

struct PriorScoringOptions {
  double inlier_rel = 0.05;  ///< |rho_hat - rho_gt| / rho_gt below this is an inlier
  int spread_grid = 4;       ///< spread = the largest fraction of priors in one cell of a g x g grid
  /// The grid covers this box of the cam0 image (shared_region.hpp: what both cameras see);
  /// empty = the whole image.
  cv::Rect2d spread_region;
  /// A prior is "on a depth edge" when the GT inverse depth in its 3x3 neighbourhood is not planar
  /// (see on_depth_edge): its GT is ambiguous at the pixel level (diagnostic only; every prior counts).
  double edge_rel = 0.05;
};

/// Ground-truth Z-depth at a sub-pixel position: inverse depth interpolated bilinearly when the
/// four neighbours lie on one plane (within 10%, planar to 1%), else the nearest pixel (no blending across
/// depth edges); 0 = no surface (sky).
double gt_depth_at(const cv::Mat& depth, const Vec2& uv);
/// True when the 3x3 GT neighbourhood of the nearest pixel is not one plane (a second difference
/// of inverse depth above `rel` of the centre's) or touches sky.
bool on_depth_edge(const cv::Mat& depth, const Vec2& uv, double rel);

struct PriorScore {
  size_t priors = 0, with_gt = 0, inliers = 0;
  size_t on_depth_edge = 0, inliers_off_edge = 0, with_gt_off_edge = 0;
  size_t tir_side = 0, tir_side_with_gt = 0, tir_side_inliers = 0;  ///< the priors the TIR-side search found
  size_t grown = 0, grown_with_gt = 0, grown_inliers = 0;           ///< the priors grown from accepted matches
  std::vector<double> rel;         ///< |rho_hat - rho_gt| / rho_gt of the priors with GT
  std::vector<double> signed_rel;  ///< rho_hat / rho_gt - 1
  std::vector<double> disparity_error_px;  ///< signed rectified disparity error d_hat - d_gt
  std::vector<double> per_prior_rel;       ///< one per prior, NaN without GT (for drawing)
  std::vector<double> per_prior_rho_gt;    ///< one per prior, NaN without GT
  std::vector<char> per_prior_edge;        ///< one per prior: GT neighbourhood spans a depth edge
  double spread_max_cell_fraction = 0;     ///< over spread_region; NaN without priors
  double spread_max_cell_fraction_image = 0;  ///< the same grid over the whole image (for comparison)
};

/// `depth_gt` is CV_32F Z-depth of cam0 (0 = sky), `cam0` its camera model.
PriorScore score_priors(const std::vector<MatchPoint>& priors, const cv::Mat& depth_gt, const CameraModel& cam0,
                        const PriorScoringOptions& options);

}  // namespace vti::matching
