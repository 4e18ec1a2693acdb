#pragma once
// A coarse dense disparity guide for the sparse matcher: semi-global matching (Hirschmueller
// 2008, 4 scanline paths) of the same modality-robust descriptor cost on a downsampled rectified
// pair. A local search over the full depth range is fooled by repeated structure (window rows of
// a facade one period apart match as well as the true one); the path aggregation carries the
// facade's ends and the ground into every pixel's disparity, and the fine search then only
// looks near it.
#include <opencv2/core.hpp>

#include "core/matching/dense_descriptor.hpp"

namespace vti::matching {

struct SgmGuideOptions {
  double p1 = 0.05;          ///< penalty of a +-1 disparity step between neighbours (cost = 1 - cosine)
  double p2 = 0.5;           ///< penalty of a larger jump (depth edge)
  double uniqueness = 1.05;  ///< aggregated second-best (>= 2 away) / best must reach this; else no guide
  double lr_tolerance = 1.0; ///< left-right check of the guide at its own resolution [px]; 0 = off
};

/// Disparity (CV_32F, in pixels of the given images; NaN where no confident value) of the
/// rectified pair `left` / `right` (CV_8U, one size) for d in [d_min, d_max]. `ok_left` /
/// `ok_right` (CV_8U, may be empty): pixels with image content (a descriptor window must lie
/// wholly on it).
cv::Mat sgm_disparity(const cv::Mat& left, const cv::Mat& right, const cv::Mat& ok_left, const cv::Mat& ok_right,
                      DescriptorKind kind, int d_min, int d_max, const SgmGuideOptions& options,
                      float ngf_eps = 4.f, float coarse_weight = 1.f);

}  // namespace vti::matching
