#pragma once
// The start of the estimator as an explicit state machine (init::InitStateMachine), on the
// frontend's thread. The Initializer performs every transition; the backend only reports what it
// found (the stereo start's point count, the monocular IMU initialisation's outcome).
//
// Stereo: waiting for IMU -> stereo bootstrap (gravity from the accelerometer; the first keyframe
//         gets metric depth from the stereo pair, or is rejected and the start retried) ->
//         visual-inertial refinement -> running.
// Cross-spectral: the monocular path, and beside it probes for a metric start from the RGB-TIR
//         matcher's priors: waiting for IMU | visual bootstrap -> prior bootstrap (the first
//         keyframe's depth from one pair's priors) -> visual-inertial refinement -> running.
// Mono:   waiting for IMU -> visual bootstrap (two-view pose with the gyro's rotation, depths
//         traced along its epipolar lines) -> IMU initialisation (in the backend, over the
//         window's visual keyframes) -> visual-inertial refinement -> running.
// Any state fails (IF) when the start takes longer than init.max_wait_s, and at once for a
// monocular configuration without an IMU.
#include <memory>
#include <string>

#include "core/common/log.hpp"
#include "core/estimator/backend.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_context.hpp"
#include "core/estimator/stage_data.hpp"
#include "core/imu/gravity_alignment.hpp"
#include "core/init/init_state_machine.hpp"
#include "core/init/visual_bootstrap.hpp"

namespace vti::estimator {

class Initializer {
 public:
  /// `status` (the facade's) receives the IF verdict and its message.
  Initializer(const StageContext& ctx, EstimatorStatus* status);

  /// Drives the start with one frame (`first_frame_t`: the first frame's stamp). Returns the
  /// reference to track this frame against, or null when the frame gets no pose.
  ReferencePtr step(const PendingFramePtr& pf, Timestamp first_frame_t, KeyframeSink& backend);

  init::InitState state() const { return machine_.state(); }
  bool initialised() const { return machine_.initialised(); }
  bool failed() const { return machine_.state() == init::InitState::kFailed; }
  const init::InitStateMachine& machine() const { return machine_; }
  /// Why the estimator is not initialised at the end of the input (empty once initialised).
  std::string unfinished_reason(const KeyframeSink& backend) const;

 private:
  /// No reference yet: the stereo or monocular start. Returns the first reference when a
  /// blocking-mode stereo start produced it with this frame.
  ReferencePtr start(const PendingFramePtr& pf, Timestamp t, Timestamp first_frame_t, KeyframeSink& backend);
  /// The first keyframe's state of a metric start.
  struct StartState {
    SE3 T_w_b;
    Vec3 v_w = Vec3::Zero(), bg = Vec3::Zero();
    std::string why;  ///< where it came from (the transition's reason)
  };
  /// Gravity from the accelerometer before t (identity without an IMU); false while invalid. A
  /// moving rig's state comes from the last static window instead when there is a recent one.
  bool gravity_start(Timestamp t, StartState* s) const;
  /// The accelerometer/gyro window of init.gravity_window_s ending at t; `full`: samples reach
  /// back to its start (the stream may begin inside it).
  imu::GravityAlignment gravity_before(Timestamp t, bool* full = nullptr) const;
  /// Remembers the gravity window ending at t when it is static (init.static_attitude_carry_s).
  void note_static_window(Timestamp t);
  /// The static anchor's state carried to t by the IMU (attitude by the bias-corrected gyro,
  /// velocity from rest); false without a recent anchor or across an IMU gap.
  bool carried_start(Timestamp t, StartState* s) const;
  /// A metric start's candidate first keyframe to the backend (its verdict: bootstrap_result()).
  void submit_first_keyframe(const PendingFramePtr& pf, const StartState& s, KeyframeSink& backend);
  /// The stereo start: the first keyframe's metric depth from the stereo pair.
  ReferencePtr stereo_start(const PendingFramePtr& pf, Timestamp t, KeyframeSink& backend);
  /// The stereo start's keyframe was rejected: back to waiting.
  void retry_metric_start(Timestamp t, KeyframeSink& backend);
  /// Cross-spectral (initializer_priors.cpp): every init.prior_probe_interval_s while the
  /// monocular path has not submitted its keyframes, a frame pair goes to the backend as a
  /// candidate first keyframe with metric depth from its priors. Returns the first reference
  /// when the probe was accepted at once (blocking mode).
  ReferencePtr prior_probe(const PendingFramePtr& pf, Timestamp t, KeyframeSink& backend);
  /// The backend's verdict on a pending probe: the first reference when it was accepted.
  ReferencePtr check_prior_probe(Timestamp t, KeyframeSink& backend);
  /// Mono: the two-view bootstrap (initializer_mono.cpp); submits its two keyframes when done.
  void mono_bootstrap(const PendingFramePtr& pf, Timestamp t, KeyframeSink& backend);
  /// Transitions that follow the published reference. False when the start failed.
  bool follow_reference(const Reference& ref, Timestamp t, Timestamp first_frame_t, const KeyframeSink& backend);
  void fail(Timestamp t, const std::string& reason, const std::string& message);

  const StageContext ctx_;
  EstimatorStatus* status_;
  init::InitStateMachine machine_;

  bool bootstrap_pending_ = false;  ///< the stereo start's keyframe is with the backend
  bool probe_pending_ = false;      ///< a prior probe is with the backend
  Timestamp last_probe_t_ = -1;
  std::string probe_note_;  ///< the pending probe's gravity estimate (the transition's reason)
  int init_kf_id_ = -1;             ///< mono: reference keyframe id at the IMU initialisation
  struct StaticAnchor {
    Timestamp t_ns = -1;  ///< end of the static window (-1: none yet)
    Mat3 R_w_b = Mat3::Identity();
    Vec3 bg = Vec3::Zero();
    Vec3 accel_mean = Vec3::Zero();  ///< the specific force at rest (gravity and accel bias)
  };
  StaticAnchor static_anchor_;
  bool in_rest_ = false;  ///< the last frame's gravity window was static
  // Mono visual bootstrap.
  std::unique_ptr<init::VisualBootstrap> vbs_;
  PendingFramePtr vbs_first_;
  SE3 vbs_T_w_b0_;
  Vec3 vbs_bg_ = Vec3::Zero();
  std::string bootstrap_note_;  ///< why the visual bootstrap has not succeeded yet (for the IF message)
};

}  // namespace vti::estimator
