#pragma once
// One candidate's search as a sequence of named gates. Each gate computes what it needs and
// returns the candidate's fate: kAccepted lets it through to the next gate. Internal to the
// matcher (match_prepared in candidate_search.cpp drives it).
#include <optional>
#include <vector>

#include "core/matching/rectified_search.hpp"
#include "core/matching/search_kernels.hpp"

namespace vti::matching::detail {

/// The floors of the gates that follow the modality: on the RGB side the candidates are RGB
/// edges and the centre check looks at the TIR; on the TIR side the other way round.
struct SideFloors {
  double centre_gradient = 0;  ///< the matched image's gradient floor at the match (0: centre check off)
  double centre_floor = 0;     ///< ... raised to the matched image's noise floor
  static SideFloors of(const CpuMatcherOptions& opt, SearchSide side, double noise_right);
};

class CandidateSearch {
 public:
  CandidateSearch(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max, const CpuMatcherOptions& opt,
                  SearchSide side, const CandidateWindow* window, bool details);
  CandidateSearch(const CandidateSearch&) = delete;  // its rows refer to its own layout
  CandidateSearch& operator=(const CandidateSearch&) = delete;
  /// Runs the candidate p through the gates. On kAccepted `match` holds the match. `trace`
  /// (optional) gets the gate values computed on the way and the disparity reached.
  CandidateFate run(const cv::Point& p, RectifiedMatch* match, CandidateTrace* trace);
  /// The window centre of the last candidate (NaN: it searched the whole range).
  double window_centre() const { return centre_; }

 private:
  void begin(const cv::Point& p);
  CandidateFate gate_descriptor();
  CandidateFate gate_range();
  CandidateFate gate_score();
  CandidateFate gate_best_inside();
  CandidateFate gate_uniqueness();
  CandidateFate gate_clipped();
  CandidateFate gate_curvature();
  CandidateFate gate_match_descriptor();
  CandidateFate gate_tir_centre();
  CandidateFate gate_split();
  CandidateFate gate_left_right();
  void refine();
  double box_fraction(const cv::Mat& integral, int x, int y) const;

  const PreparedImage &left_, &right_;
  const CpuMatcherOptions& opt_;
  const CandidateWindow* window_;  // null or without centre: the whole range
  const bool windowed_, details_;
  const SideFloors floors_;
  const Layout layout_;
  const int n_, W_, H_, r_, dlo_all_, dhi_all_;
  const double cos2_min_;
  const bool clip_check_;
  cv::Mat sat_l_, sat_r_, dark_l_, dark_r_;  // integral images of the clipped (and, for the trace, dark) pixels
  DescriptorRow left_row_, right_row_;
  std::vector<float> cost_[kParts], back_, dl_, dr_, dots_;
  FineScratch fine_scratch_;
  // The current candidate.
  cv::Point p_;
  CandidateTrace cur_;
  float energy_left_ = 0;
  int dlo_ = 0, dhi_ = 0, nd_ = 0, d1_ = 0;
  SearchResult best_;
  double centre_ = NAN, disparity_ = NAN, trace_d_ = NAN;
};

/// A match the candidate gates accepted, with what the set gates need of it.
struct AcceptedMatch {
  RectifiedMatch match;
  double window_centre = NAN;  ///< NaN: searched over the whole range
  size_t trace_index = 0;      ///< its entry in the trace (when traced)
};

/// The coarse-scale gate (coarse_tolerance_px, coarse_levels), compiled for AVX2 too: drops the matches whose best
/// disparity on a coarser pyramid level disagrees, marking their trace entries kCoarse.
void coarse_gate(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max, const CpuMatcherOptions& opt,
                 double window_radius, std::vector<AcceptedMatch>* accepted, std::vector<CandidateTrace>* trace);

/// The neighbour-support gate (min_support): drops the matches with too few compatible
/// neighbours, marking their trace entries kSupport. `accepted` is in row order.
void support_gate(const CpuMatcherOptions& opt, std::vector<AcceptedMatch>* accepted, std::vector<CandidateTrace>* trace);

}  // namespace vti::matching::detail
