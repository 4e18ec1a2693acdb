#pragma once
// The cross-spectral estimator's source of metric inverse-depth priors: each new keyframe's
// synchronised RGB/TIR pair (TIR through Fieldscale) goes to the matcher, whose labelled matches
// come back later as priors for the keyframe's RGB-hosted points.
// - kRealtime: the AsyncMatcher's own low-priority thread; the window never waits for it, and
//   collect() returns whatever finished since the last call.
// - kBlocking: the match runs at submit(), and collect() hands it out; the backend collects before
//   it submits the new keyframe, so the window sees a one-keyframe lag in every run
//   (bit-identical output).
#include <map>
#include <memory>
#include <vector>

#include "core/common/latency_stats.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"
#include "core/matching/async_matcher.hpp"
#include "core/thermal/fieldscale.hpp"

namespace vti::estimator {

class PriorService {
 public:
  /// `geometry`: the rig's RGB-TIR pair (matching::make_pair_geometry).
  PriorService(const Rig& rig, const PriorOptions& options, std::shared_ptr<const matching::PairGeometry> geometry,
               Mode mode, LatencyRegistry* latency);
  ~PriorService();

  /// Sends the keyframe's pair when both images are live; false (counted) when TIR is not.
  bool submit(int kf_id, const PreparedFrame& frame);
  /// Matches the keyframe's pair now, on the caller's thread (the metric start); empty priors
  /// when a TIR image is not live.
  matching::MatchOutput match_now(int kf_id, const PreparedFrame& frame);
  /// Finished results not collected yet.
  std::vector<matching::MatchOutput> collect();
  /// Stops the matcher's thread (what is queued is dropped).
  void shutdown();
  int queue_dropped() const;
  /// The request of a keyframe pair; false when an image is not live (NUC, freeze).
  bool make_request(int kf_id, const PreparedFrame& frame, matching::MatchRequest* req);
  /// Wall time since keyframe kf_id was submitted [ms] (-1 when unknown): the injection lag.
  double since_submit_ms(int64_t kf_id) const;

 private:
  const Rig& rig_;
  const PriorOptions& o_;
  std::shared_ptr<const matching::PairGeometry> geometry_;
  Mode mode_;
  LatencyRegistry* lat_;
  thermal::Fieldscale rgb_scale_, tir_scale_;  ///< the matching streams' state
  std::unique_ptr<matching::Matcher> sync_matcher_;  ///< blocking mode and match_now()
  std::unique_ptr<matching::AsyncMatcher> async_;
  std::vector<matching::MatchOutput> ready_;  ///< blocking: computed, handed out at the next collect()
  std::map<int64_t, double> submit_ms_;       ///< wall clock of each submission
};

}  // namespace vti::estimator
