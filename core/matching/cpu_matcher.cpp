#include "core/matching/cpu_matcher.hpp"

#include <algorithm>

#include "core/common/error.hpp"
#include "core/thermal/column_pattern.hpp"

namespace vti::matching {

const char* candidate_fate_name(CandidateFate f) {
  static const char* const names[] = {"accepted",   "no_descriptor", "no_window",        "range_edge", "score",
                                      "uniqueness", "clipped",       "curvature",        "match_descriptor",
                                      "tir_centre", "split",         "left_right",       "coarse",     "support"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<size_t>(CandidateFate::kCount), "a name per fate");
  const int i = static_cast<int>(f);
  return i >= 0 && i < static_cast<int>(CandidateFate::kCount) ? names[i] : "?";
}

cv::Mat CpuMatcher::destriped(const cv::Mat& tir) const {
  if (options_.destripe_px <= 0) return tir;
  // Column fixed-pattern noise survives Fieldscale and is a periodic texture that matches RGB
  // edges at a wrong disparity. Into a new buffer: `tir` shares the caller's image.
  cv::Mat out;
  thermal::remove_column_pattern(tir, options_.destripe_px).convertTo(out, CV_8U);
  return out;
}

RectifiedPair CpuMatcher::rectify(const MatchRequest& req, const PairGeometry& g) const {
  const StereoRectifier& rect = g.rectifier;
  require(!req.rgb_grey.empty() && !req.tir_8u.empty(), "match request " + std::to_string(req.keyframe_id) + " has an empty image");
  RectifiedPair p;
  p.left = rect.rectify_left(req.rgb_grey);
  p.right = rect.rectify_right(destriped(req.tir_8u));
  const double zmin = options_.min_depth_m > 0 ? options_.min_depth_m : g.min_depth_m;
  const double zmax = options_.max_depth_m > 0 ? options_.max_depth_m : g.max_depth_m;
  require(zmin > 0 && zmax > zmin, "invalid matcher depth range", {"", 0, "min_depth_m/max_depth_m"});
  // d = f B / z; one pixel of slack on each side so the sub-pixel fit has both neighbours.
  p.d_min = std::max(0.0, rect.fb() / zmax - 1.0);
  p.d_max = rect.fb() / zmin + 1.0;
  return p;
}

PreparedPair CpuMatcher::prepare(const MatchRequest& req, const PairGeometry& g) const {
  PreparedPair p;
  p.rectified = rectify(req, g);
  p.left = prepare_image(p.rectified.left, g.rectifier.valid_left(), options_);
  p.right = prepare_image(p.rectified.right, g.rectifier.valid_right(), options_);
  return p;
}

MatchSet CpuMatcher::match_traced(const MatchRequest& req, const PairGeometry& g, std::vector<CandidateTrace>* trace,
                                  std::vector<CandidateTrace>* tir_trace) const {
  MatchSet set = match_traced(prepare(req, g), g, trace, tir_trace);
  set.keyframe_id = req.keyframe_id;
  set.t_ns = req.t_ns;
  return set;
}

MatchSet CpuMatcher::match_traced(const PreparedPair& pair, const PairGeometry& g, std::vector<CandidateTrace>* trace,
                                  std::vector<CandidateTrace>* tir_trace_out) const {
  const StereoRectifier& rect = g.rectifier;
  MatchSet set;
  // The trace is kept even when the caller wants none: its fate counts are the matcher's own
  // rejection histogram (MatchSet::candidate_fates), a few kB per pair.
  std::vector<CandidateTrace> local;
  std::vector<CandidateTrace>* tr = trace ? trace : &local;
  std::vector<CandidateTrace> tir_local;
  std::vector<CandidateTrace>& tir_trace = tir_trace_out ? *tir_trace_out : tir_local;
  const TraceDetail detail = trace || tir_trace_out ? TraceDetail::kFull : TraceDetail::kFates;
  const auto rm = match_prepared_both_sides(pair.left, pair.right, pair.rectified.d_min, pair.rectified.d_max, options_,
                                            &set.candidates, tr, &tir_trace, detail);
  for (const auto& t : *tr) ++set.candidate_fates[candidate_fate_name(t.fate)];
  for (const auto& t : tir_trace) {
    ++set.tir_side_fates[candidate_fate_name(t.fate)];
    ++set.candidate_fates[candidate_fate_name(t.fate)];
  }
  set.matches.reserve(rm.size());
  for (const auto& m : rm) {
    Correspondence c;
    if (!rect.rect_to_left(m.left, &c.uv_rgb) || !rect.rect_to_right(m.right, &c.uv_tir)) continue;
    // Both must land inside their raw images; rectification borders are black.
    if (!rect.left().model.in_image(c.uv_rgb) || !rect.right().model.in_image(c.uv_tir)) continue;
    c.score = m.score;
    c.uniqueness = m.uniqueness;
    c.tir_side = m.tir_side;
    c.grown = m.grown;
    set.grown += m.grown;
    set.matches.push_back(c);
  }
  return set;
}

}  // namespace vti::matching
