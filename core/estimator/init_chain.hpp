#pragma once
// The keyframes a monocular IMU initialisation uses (init.mono_imu_span_s): every keyframe since
// the visual bootstrap with its preintegration from the one before, those the visual window has
// marginalised included. DM-VIO's coarse initialiser keeps all frames since its start for the
// same reason: a longer span sees more change of velocity, which makes the scale observable.
#include <memory>
#include <vector>

#include "core/imu/imu_initializer.hpp"
#include "core/imu/preintegration.hpp"
#include "core/io/trajectory.hpp"

namespace vti::estimator {

/// One keyframe of the chain: its stamp and the preintegration from the keyframe before it.
struct InitLink {
  Timestamp t_ns = 0;
  std::shared_ptr<const imu::Preintegration> preint;
};

/// The chain's last unbroken run (each preintegration starting at the previous link's stamp)
/// within `span_ns` of its newest link, as camera poses (T_w_b of `poses`, found by stamp, times
/// T_b_c) and the preintegrations between them. False with fewer than `min_keyframes` links or a
/// link without a pose.
bool init_chain_inputs(const std::vector<InitLink>& chain, const std::vector<StampedPose>& poses, const SE3& T_b_c,
                       Timestamp span_ns, size_t min_keyframes, std::vector<imu::VisualKeyframe>* vk,
                       std::vector<imu::Preintegration>* pre);

/// Keeps the states of `r` (one per keyframe stamped `chain_t`) of the keyframes stamped `window_t`,
/// in that order. False, with `r` unchanged, when a window keyframe is not among them.
bool keep_window_states(const std::vector<Timestamp>& chain_t, const std::vector<Timestamp>& window_t,
                        imu::ImuInitResult* r);

}  // namespace vti::estimator
