#pragma once
// The evaluation's figures: top view (x-y) of several methods against ground truth after their
// alignment, and translation error over time.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval/evaluate.hpp"

namespace vti::eval {

struct MethodTrack {
  std::string label;
  const EvalResult* result = nullptr;  ///< est_aligned, ate_trans_errors, gt_matched are used
};

/// Ground truth (full, dashed black) and each method's aligned estimate, metres, equal aspect.
cv::Mat plot_top_view(const std::string& title, const TrajectoryData& gt, const std::vector<MethodTrack>& methods);

/// ATE translation error per matched pose against time since the ground truth's first stamp.
cv::Mat plot_error_over_time(const std::string& title, const TrajectoryData& gt, const std::vector<MethodTrack>& methods);

}  // namespace vti::eval
