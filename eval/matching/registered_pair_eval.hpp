#pragma once
// Matching on a pixel-registered RGB/thermal pair (LLVIP): the true warp is the identity, so the
// pair is already rectified and every correct match has disparity 0. The matcher searches
// [-search_px, +search_px] along the row; the error of a match is |disparity| (the search is 1-D,
// so the vertical error is 0 by construction).
#include <map>
#include <opencv2/core.hpp>
#include <string>

#include "core/matching/cpu_matcher.hpp"

namespace vti::matching {

struct RegisteredPairStats {
  int candidates = 0;
  int matches = 0;
  double within_1px = 0;  ///< fraction of matches with |error| <= 1 px (evaluated resolution)
  double within_2px = 0;  ///< ... <= 2 px
  double median_error_px = 0;
  double median_signed_px = 0;  ///< median disparity: a registration offset of the pair shows here
  double ms = 0;          ///< matching time (descriptors + search), one thread
  std::map<std::string, int> candidate_fates;  ///< both sides' candidates by fate (candidate_fate_name)
  int grown = 0;                               ///< matches growing added (not in candidate_fates)
  int searched = 0;          ///< candidates whose search found a best disparity (any fate)
  int best_within_2px = 0;   ///< ... and that best within 2 px of the truth: what a perfect filter could keep
  std::map<std::string, int> fates_best_within_2px;  ///< those by fate
};

/// `visible`, `thermal`: 8-bit grey of the same size. `scale` resamples both first (0.5 turns
/// LLVIP's 1280x1024 into the rig's 640x512); errors are in pixels of the resampled images.
RegisteredPairStats evaluate_registered_pair(const cv::Mat& visible, const cv::Mat& thermal, double scale,
                                             int search_px, const CpuMatcherOptions& options);

}  // namespace vti::matching
