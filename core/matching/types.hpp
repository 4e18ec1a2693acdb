#pragma once
// Plain data exchanged by the cross-spectral matching module: the request (one synchronised
// RGB/TIR keyframe pair), the matcher's correspondences, and the labelled triangulated points.
#include <cstdint>
#include <opencv2/core.hpp>
#include <map>
#include <string>
#include <vector>

#include "core/common/time.hpp"
#include "core/geometry/lie.hpp"

namespace vti::matching {

/// One synchronised keyframe pair. Images are the *raw* (distorted, unrectified) frames of the
/// two cameras; rectification is the matcher's business so that a deep matcher working on raw
/// images can fill the same interface.
struct MatchRequest {
  int64_t keyframe_id = -1;
  Timestamp t_ns = 0;
  cv::Mat rgb_grey;  ///< cam0, CV_8UC1 grey
  cv::Mat tir_8u;    ///< cam3, CV_8UC1 Fieldscale-enhanced thermal
};

/// A correspondence in raw pixel coordinates of both cameras.
struct Correspondence {
  Vec2 uv_rgb = Vec2::Zero();  ///< pixel in cam0 (RGB)
  Vec2 uv_tir = Vec2::Zero();  ///< pixel in cam3 (TIR)
  double score = 0;            ///< similarity in [0, 1] (higher is better)
  double uniqueness = 0;       ///< best / second-best cost ratio; > 1, higher is more distinctive
  bool tir_side = false;       ///< picked in the TIR image and searched along the RGB row (else the reverse)
  bool grown = false;          ///< found by growing from the accepted matches (searched near their disparity only)
};

struct MatchSet {
  int64_t keyframe_id = -1;
  Timestamp t_ns = 0;
  std::vector<Correspondence> matches;
  int candidates = 0;  ///< points the matcher tried (before its own consistency checks)
  /// How many candidates each of the matcher's own checks rejected (name -> count, "accepted"
  /// included); empty for matchers that do not report it.
  std::map<std::string, int> candidate_fates;
  std::map<std::string, int> tir_side_fates;  ///< the TIR-side candidates' share of candidate_fates (tir_candidates)
  int grown = 0;  ///< matches found by growing from the accepted ones (a second pass: not in candidate_fates)
};

/// Why a match became a seed instead of a prior. kNone means it is a prior.
enum class RejectReason {
  kNone = 0,
  kEpipolar,          ///< vertical offset in the rectified pair above the gate
  kNegativeDepth,     ///< the rays meet behind a camera
  kDisparityRange,    ///< rectified disparity outside the configured range
  kDepthRange,        ///< metric depth outside the configured range
  kReprojection,      ///< the triangulated point does not reproject onto both pixels
};
const char* reject_reason_name(RejectReason r);

/// A triangulated match, labelled.
struct MatchPoint {
  Vec2 uv_rgb = Vec2::Zero();   ///< host pixel in cam0
  Vec2 uv_tir = Vec2::Zero();
  double rho_hat = 0;           ///< metric inverse depth 1/z in cam0 [1/m] (0 when untriangulable)
  double sigma_rho = 0;         ///< its standard deviation [1/m]
  double score = 0;
  double epipolar_error_px = 0; ///< |dy| in the rectified pair
  double disparity_px = 0;      ///< rectified disparity
  double reprojection_error_px = 0;
  RejectReason reason = RejectReason::kNone;
  bool tir_side = false;        ///< the correspondence's candidate was picked in the TIR image
  bool grown = false;           ///< the correspondence was grown from accepted matches
  bool is_prior() const { return reason == RejectReason::kNone; }
};

/// What the asynchronous service hands back for one keyframe.
struct MatchOutput {
  int64_t keyframe_id = -1;
  Timestamp t_ns = 0;
  std::vector<MatchPoint> priors;  ///< passed every filter: metric anchors
  std::vector<MatchPoint> seeds;   ///< failed a filter; `reason` says which
  int candidates = 0;
  std::map<std::string, int> candidate_fates;  ///< from MatchSet
  std::map<std::string, int> tir_side_fates;   ///< from MatchSet
  int grown = 0;                               ///< from MatchSet
  double latency_ms = 0;   ///< submit -> result ready (queueing included)
  double compute_ms = 0;   ///< matcher + triangulation only
  std::string error;       ///< non-empty when the matcher threw; priors/seeds are then empty
};

}  // namespace vti::matching
