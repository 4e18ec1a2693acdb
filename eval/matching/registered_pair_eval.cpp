#include "eval/matching/registered_pair_eval.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"

namespace vti::matching {

RegisteredPairStats evaluate_registered_pair(const cv::Mat& visible, const cv::Mat& thermal, double scale,
                                             int search_px, const CpuMatcherOptions& options) {
  require(visible.size() == thermal.size(), "registered pair images differ in size");
  cv::Mat l = visible, r = thermal;
  if (scale != 1.0) {
    cv::resize(visible, l, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::resize(thermal, r, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  RegisteredPairStats s;
  const double t0 = now_ms();
  std::vector<CandidateTrace> trace, tir_trace;
  const auto m = match_rectified_both_sides(l, r, -search_px, search_px, options, &s.candidates, cv::Mat(), cv::Mat(),
                                            &trace, &tir_trace, TraceDetail::kFates);
  s.ms = now_ms() - t0;
  for (const auto* tr : {&trace, &tir_trace})
    for (const auto& t : *tr) {
      ++s.candidate_fates[candidate_fate_name(t.fate)];
      if (!std::isfinite(t.disparity)) continue;
      ++s.searched;
      if (std::abs(t.disparity) > 2.0) continue;
      ++s.best_within_2px;
      ++s.fates_best_within_2px[candidate_fate_name(t.fate)];
    }
  s.matches = static_cast<int>(m.size());
  s.grown = static_cast<int>(std::count_if(m.begin(), m.end(), [](const RectifiedMatch& x) { return x.grown; }));
  if (m.empty()) return s;
  std::vector<double> err, sgn;
  for (const auto& x : m) sgn.push_back(x.disparity);
  std::nth_element(sgn.begin(), sgn.begin() + sgn.size() / 2, sgn.end());
  s.median_signed_px = sgn[sgn.size() / 2];
  for (const auto& x : m) err.push_back(std::abs(x.disparity));
  s.within_1px = std::count_if(err.begin(), err.end(), [](double e) { return e <= 1.0; }) / double(err.size());
  s.within_2px = std::count_if(err.begin(), err.end(), [](double e) { return e <= 2.0; }) / double(err.size());
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  s.median_error_px = err[err.size() / 2];
  return s;
}

}  // namespace vti::matching
