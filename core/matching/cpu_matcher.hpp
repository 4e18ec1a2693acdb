#pragma once
// The built-in CPU cross-spectral matcher. Sparse: candidates are the strongest-gradient pixel
// of each grid cell of the rectified RGB image (and of the rectified TIR image); each is
// searched along its row of the other image over the disparity range implied by the depth
// range, with the modality-robust NGF2 descriptor (dense_descriptor.hpp), and passes a sequence
// of gates (candidate_search.hpp, set_gates.cpp); growing then searches the unmatched candidates
// near their accepted neighbours' disparity. docs/matching.md describes the gates.
#include <string>
#include <vector>

#include "core/matching/candidate_trace.hpp"
#include "core/matching/cpu_matcher_options.hpp"
#include "core/matching/matcher.hpp"
#include "core/matching/prepared_image.hpp"
#include "core/matching/rectified_search.hpp"

namespace vti::matching {

/// What the CPU matcher searches: the rectified RGB (left) and TIR (right, destriped first when
/// configured) images and the disparity range of the configured depths.
struct RectifiedPair {
  cv::Mat left, right;
  double d_min = 0, d_max = 0;
};

/// A request as the CPU matcher searches it: the rectified pair and both images prepared.
struct PreparedPair {
  RectifiedPair rectified;
  PreparedImage left, right;
};

class CpuMatcher : public Matcher {
 public:
  explicit CpuMatcher(CpuMatcherOptions options = {}) : options_(std::move(options)) {}
  std::string name() const override { return "cpu-ngf2"; }
  MatchSet match(const MatchRequest& request, const PairGeometry& geometry) override {
    return match_traced(request, geometry, nullptr);
  }
  /// match() with every candidate's fate in rectified coordinates (diagnostics); `tir_trace`
  /// (optional) gets the TIR-side candidates' (`left` = the TIR pixel). The traces are
  /// TraceDetail::kFull when the caller asks for either, else fates only.
  MatchSet match_traced(const MatchRequest& request, const PairGeometry& geometry, std::vector<CandidateTrace>* trace,
                        std::vector<CandidateTrace>* tir_trace = nullptr) const;
  /// match_traced on a request already prepared (keyframe id and time left unset).
  MatchSet match_traced(const PreparedPair& pair, const PairGeometry& geometry, std::vector<CandidateTrace>* trace,
                        std::vector<CandidateTrace>* tir_trace = nullptr) const;
  /// The request as match() searches it (a ground-truth evaluation scores the truth on these images).
  PreparedPair prepare(const MatchRequest& request, const PairGeometry& geometry) const;

  const CpuMatcherOptions& options() const { return options_; }

 private:
  RectifiedPair rectify(const MatchRequest& request, const PairGeometry& geometry) const;
  /// The 8-bit TIR image with its column pattern removed (destripe_px; else `tir` itself).
  cv::Mat destriped(const cv::Mat& tir) const;

  CpuMatcherOptions options_;
};

}  // namespace vti::matching
