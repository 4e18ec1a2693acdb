#pragma once
// IMU measurements and ground truth from the continuous trajectory.
//   gyro  = omega_b + b_g + n_g
//   accel = R_w_b^T (a_w - g_w) + b_a + n_a,   g_w = (0, 0, -g)
// White noise has the discrete standard deviation density * sqrt(rate) (Kalibr's convention);
// biases follow a random walk with density * sqrt(dt) per step.
#include <vector>

#include "core/io/types.hpp"
#include "sequences/rig.hpp"
#include "sequences/trajectory.hpp"

namespace vti::sequences {

struct ImuSimulation {
  std::vector<ImuSample> samples;
  std::vector<GroundTruthState> groundtruth;  ///< at the same stamps, with the true biases
};

/// Samples [t0_ns, t0_ns + duration] at the IMU rate. `noise_free` leaves out noise and biases.
ImuSimulation simulate_imu(const PlatformTrajectory& traj, int64_t t0_ns, const ImuNoise& noise, uint64_t seed,
                           bool noise_free = false);

}  // namespace vti::sequences
