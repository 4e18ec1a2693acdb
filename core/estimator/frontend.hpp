#pragma once
// The frontend stage, on the caller's thread: preprocesses each frame set, tracks it against the
// backend's latest reference (coarse-to-fine direct alignment from several motion hypotheses),
// coasts on the IMU through short outages, counts failures, and decides keyframes. It reads the
// backend only through KeyframeSink (reference, idle) and hands it plain KeyframeJobs.
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/latency_stats.hpp"
#include "core/common/log.hpp"
#include "core/estimator/backend.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/immature_tracer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_context.hpp"
#include "core/estimator/stage_data.hpp"

namespace vti::estimator {

class Frontend {
 public:
  /// `status` (the facade's) receives the frontend's counters and the TF verdict.
  Frontend(const StageContext& ctx, EstimatorStatus* status);

  /// Repetition check per stream, then the tracking pyramids: the host camera's, and every
  /// camera's whose immature points are traced in each frame; the other cameras' pyramids are
  /// left to the backend (only keyframes use them).
  PendingFramePtr preprocess(const FrameSet& fs);
  /// Consecutive frame sets in which some camera repeated its image.
  int frozen_run() const { return frozen_run_; }
  Timestamp first_frame_t() const { return first_frame_t_; }
  /// The tracers' seed counters (narrowed, created, disagreeing, host_gone), summed over cameras.
  SeedCounters seed_counters() const;

  /// Tracks `pf` against `ref` and submits a keyframe job to `backend` when one is due. The
  /// estimate is invalid when tracking is lost (then the status says why).
  FrameEstimate track(const PendingFramePtr& pf, const Reference& ref, KeyframeSink& backend);

  /// Declares the track lost (TF) once, with its reason.
  void mark_lost(Timestamp t, const std::string& why);

 private:
  /// A new reference keyframe: tracking restarts from its affine brightness.
  void on_new_reference(const Reference& ref);
  /// IMU prediction of the body pose at t from the reference state.
  bool imu_predict(const Reference& ref, Timestamp t, SE3* T_w_b) const;
  /// Pose hypotheses relative to the reference camera, best guess first.
  std::vector<SE3> hypotheses(const Reference& ref, const SE3* T_pred) const;
  /// Aligns the frame from each hypothesis until one is good enough; the best result.
  frontend::TrackingResult align(const PreparedFrame& pf, const Reference& ref, const SE3* T_pred, int* tried) const;
  /// Books this frame's alignment; true when recent failures are too many (the track is lost).
  bool too_many_failures(Timestamp t, bool failed);
  /// No alignment: IMU pose while coasting is allowed; false when the track is lost.
  bool coast(Timestamp t, bool have_pred, const SE3& T_pred, FrameEstimate* est);
  void maybe_submit_keyframe(const PendingFramePtr& pf, const Reference& ref, const frontend::TrackingResult& best,
                             bool have_pred, KeyframeSink& backend, FrameEstimate* est);

  const StageContext ctx_;
  EstimatorStatus* status_;
  std::vector<RepeatDetector> repeats_;
  std::vector<photometric::IntensityWindow> windows_;  ///< per stream: the fixed TIR window, once set
  std::vector<ImmatureTracer> tracers_;  ///< traced rigs (mono, cross-spectral): one per hosting camera

  Timestamp first_frame_t_ = -1;
  Timestamp coast_start_t_ = -1;
  int frozen_run_ = 0;
  std::deque<std::pair<Timestamp, bool>> recent_alignments_;  ///< (stamp, failed) of recent usable frames
  std::optional<StampedPose> last_pose_, prev_pose_;
  int tracked_ref_id_ = -1;
  bool awaiting_reanchor_ = false;  ///< tracking failed against the current reference; a new one is due
  double alpha_ = 0, b_ = 0, first_rmse_ = -1, last_good_rmse_ = -1;
  /// Cross-spectral: the TIR camera's relative affine, valid while it is aligned too.
  bool partner_tracked_ = false;
  double alpha1_ = 0, b1_ = 0;
};

}  // namespace vti::estimator
