#pragma once
// What the rectified search gives back: its matches, and (optionally) every candidate's path
// through the gates, which diagnostics and the matcher's own rejection histogram read.
#include <cmath>

#include "core/geometry/lie.hpp"

namespace vti::matching {

/// A match in the rectified pair: right.x = left.x - disparity, right.y = left.y.
struct RectifiedMatch {
  Vec2 left = Vec2::Zero();
  Vec2 right = Vec2::Zero();
  double disparity = 0;
  double score = 0;
  double uniqueness = 0;
  bool tir_side = false;  // found by the TIR-side search (candidate picked in the TIR image)
  bool grown = false;     // found by growing from the accepted matches (grow_rounds)
};

/// A candidate's fate: accepted, or the gate that rejected it, in the order the gates run.
enum class CandidateFate {
  kAccepted = 0,
  kNoDescriptor,     // the candidate has no descriptor with structure
  kNoWindow,         // a windowed search (growing) has no window for it
  kRangeEdge,        // the search range is too short, or its best lies on the range's edge
  kScore,            // the best similarity is under min_score
  kUniqueness,       // the runner-up is too close (uniqueness_ratio)
  kClipped,          // a descriptor window is too clipped (max_clipped_fraction)
  kCurvature,        // the fine cost's minimum is too flat (min_curvature)
  kMatchDescriptor,  // the matched pixel has no descriptor with structure
  kTirCentre,        // the candidate's edge is missing at the match (min_tir_gradient, orientation)
  kSplit,            // the window's halves disagree on the disparity (split_tolerance_px)
  kLeftRight,        // the backward search disagrees (lr_tolerance_px)
  kCoarse,           // the coarse levels disagree (coarse_tolerance_px)
  kSupport,          // too few compatible neighbours (min_support)
  kCount
};
const char* candidate_fate_name(CandidateFate f);

/// One candidate's path through the search (diagnostics: which gate rejects what).
struct CandidateTrace {
  Vec2 left = Vec2::Zero();
  double disparity = NAN;  // the best (sub-pixel once refined) disparity when one was found
  CandidateFate fate = CandidateFate::kNoDescriptor;
  // The gate values computed before the candidate's fate was decided (NaN = not reached).
  double score = NAN, uniqueness = NAN, split_dev = NAN, lr_diff = NAN, coarse_diff = NAN, gradient = NAN;
  double window_centre = NAN;  // the windowed search's centre disparity (growing)
  double tir_gradient = NAN;   // |grad| of the TIR at the match (0..255 scale)
  double rgb_gradient = NAN;   // |grad| of the RGB at the candidate
  double curvature = NAN;      // second derivative of the fine cost at its minimum [1/px^2]
  double fine_cost = NAN;      // the fine cost at its minimum
  double noise_left = NAN, noise_right = NAN;  // each image's noise sigma (estimate_noise_sigma)
  double rgb_sat = NAN, tir_sat = NAN;    // fraction of the descriptor window at >= 250 (clipped)
  double rgb_dark = NAN, tir_dark = NAN;  // ... at <= 5
  int support = -1;
  /// The search's strongest local minima (integer disparity, similarity), best first, up to
  /// kTraceMinima of them, for candidates past the similarity floor.
  static constexpr int kTraceMinima = 4;
  double minima_d[kTraceMinima] = {NAN, NAN, NAN, NAN}, minima_score[kTraceMinima] = {NAN, NAN, NAN, NAN};
};

/// How much a trace records: the fates alone (and the gate values that decide them), what the
/// matcher's own rejection histogram needs, or also the diagnostics beside them (window
/// saturation and darkness, the TIR gradient at the match, the cost minima) that cost time.
enum class TraceDetail { kFates, kFull };

}  // namespace vti::matching
