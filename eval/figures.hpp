#pragma once
// The evaluation's figures: top view (x-y) of several methods against ground truth after their
// alignment, translation error over time, and the matcher's priors per pair along a sequence.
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

/// One matcher evaluation along its sequence (`vti match-eval`), a value per evaluated pair: priors
/// and seeds per pair above, the pair's prior inlier rate below (NaN: a pair without priors with
/// GT, left out) with `target_rate` as a dashed line. `t_s`: the pairs' times since the first.
struct MatchEvalPairs {
  std::string title;
  std::vector<double> t_s, priors, seeds, inlier_rate;
  double target_rate = 0.95;  ///< the issue's DAY-OUT target (0.90 on the other sequences)
};
cv::Mat plot_match_eval_pairs(const MatchEvalPairs& pairs);

}  // namespace vti::eval
