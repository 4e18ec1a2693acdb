#include "sequences/imu_sim.hpp"

#include <cmath>

#include "sequences/noise.hpp"

namespace vti::sequences {

ImuSimulation simulate_imu(const PlatformTrajectory& traj, int64_t t0_ns, const ImuNoise& noise, uint64_t seed,
                           bool noise_free) {
  ImuSimulation sim;
  const int64_t dt_ns = static_cast<int64_t>(std::llround(1e9 / noise.rate_hz));
  const double dt = dt_ns * 1e-9;
  const int n = static_cast<int>(std::floor(traj.duration_s() / dt)) + 1;
  SeqRng rng(hash_combine(seed, 0x1A0));
  Vec3 bg = Vec3::Zero(), ba = Vec3::Zero();
  if (!noise_free) {
    for (int k = 0; k < 3; ++k) bg[k] = noise.initial_gyro_bias_sigma * rng.normal();
    for (int k = 0; k < 3; ++k) ba[k] = noise.initial_accel_bias_sigma * rng.normal();
  }
  const double sg = noise.gyro_noise_density * std::sqrt(noise.rate_hz);
  const double sa = noise.accel_noise_density * std::sqrt(noise.rate_hz);
  const double swg = noise.gyro_random_walk * std::sqrt(dt);
  const double swa = noise.accel_random_walk * std::sqrt(dt);
  const Vec3 g_w(0, 0, -noise.gravity);
  sim.samples.reserve(n);
  sim.groundtruth.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const BodyState s = traj.state(t);
    ImuSample m;
    m.t_ns = t0_ns + i * dt_ns;
    m.gyro = s.omega_b;
    m.accel = s.T_w_b.so3().conjugate() * (s.a_w - g_w);
    GroundTruthState gt;
    gt.t_ns = m.t_ns;
    gt.T_w_b = s.T_w_b;
    gt.v_w = s.v_w;
    if (!noise_free) {
      m.gyro += bg + sg * Vec3(rng.normal(), rng.normal(), rng.normal());
      m.accel += ba + sa * Vec3(rng.normal(), rng.normal(), rng.normal());
      gt.gyro_bias = bg;
      gt.accel_bias = ba;
      bg += swg * Vec3(rng.normal(), rng.normal(), rng.normal());
      ba += swa * Vec3(rng.normal(), rng.normal(), rng.normal());
    }
    sim.samples.push_back(m);
    sim.groundtruth.push_back(gt);
  }
  return sim;
}

}  // namespace vti::sequences
