#pragma once
// The search on a rectified RGB/TIR pair: candidates picked in one image, each searched along
// its row of the other over [d_min, d_max] and passed through a sequence of gates
// (candidate_search.hpp), then the gates that look at the accepted set (set_gates.hpp); the
// TIR side and the growing pass on top (both_sides.cpp).
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "core/matching/candidate_trace.hpp"
#include "core/matching/cpu_matcher_options.hpp"
#include "core/matching/prepared_image.hpp"

namespace vti::matching {

/// A per-candidate search window: the candidate at (x, y) of the left image searches only
/// centre(x, y) +- radius_px (its left-right and coarse checks too); NaN skips it (kNoWindow).
/// Without `centre` only the candidate list is given, and every candidate searches the range.
struct CandidateWindow {
  std::function<double(int x, int y)> centre;
  double radius_px = 2.0;
  const std::vector<cv::Point>* candidates = nullptr;  ///< select_candidates' list, when known (else selected anew)
};

/// The search on prepared images (their descriptors built with `options`' descriptor settings):
/// candidates of `left` searched in `right`. `side` kTir: `left` is the mirrored TIR image and
/// `right` the mirrored RGB one (the sensor floors follow the modality). `trace` (optional) gets
/// every candidate's fate.
std::vector<RectifiedMatch> match_prepared(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max,
                                           const CpuMatcherOptions& options, int* candidates = nullptr,
                                           std::vector<CandidateTrace>* trace = nullptr,
                                           TraceDetail detail = TraceDetail::kFull, const CandidateWindow* window = nullptr,
                                           SearchSide side = SearchSide::kRgb);

/// The RGB-side search on an already rectified 8-bit pair, disparities in [d_min, d_max] (may be
/// negative: used on the registered LLVIP pairs, where the truth is 0). `valid_left` /
/// `valid_right` (CV_8U, optional): where each image has content; a descriptor window must lie
/// wholly inside it.
std::vector<RectifiedMatch> match_rectified(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                            const CpuMatcherOptions& options, int* candidates = nullptr,
                                            const cv::Mat& valid_left = cv::Mat(), const cv::Mat& valid_right = cv::Mat(),
                                            std::vector<CandidateTrace>* trace = nullptr);

/// match_rectified, then (options.tir_candidates) the TIR-side matches not within 2 px of an
/// RGB-side one appended, then growing (options.grow_rounds). `candidates` counts both sides'
/// first-pass candidates; `tir_trace` gets the TIR side's fates (a trace entry's `left` is the
/// TIR candidate pixel).
std::vector<RectifiedMatch> match_rectified_both_sides(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                                       const CpuMatcherOptions& options, int* candidates = nullptr,
                                                       const cv::Mat& valid_left = cv::Mat(),
                                                       const cv::Mat& valid_right = cv::Mat(),
                                                       std::vector<CandidateTrace>* trace = nullptr,
                                                       std::vector<CandidateTrace>* tir_trace = nullptr,
                                                       TraceDetail detail = TraceDetail::kFull);

/// match_rectified_both_sides on images prepared with `options` (prepare_image); the TIR side
/// takes their mirrored() views.
std::vector<RectifiedMatch> match_prepared_both_sides(const PreparedImage& left, const PreparedImage& right, double d_min,
                                                      double d_max, const CpuMatcherOptions& options, int* candidates = nullptr,
                                                      std::vector<CandidateTrace>* trace = nullptr,
                                                      std::vector<CandidateTrace>* tir_trace = nullptr,
                                                      TraceDetail detail = TraceDetail::kFull);

}  // namespace vti::matching
