// The trajectory and the IMU: derivatives are consistent, noise-free IMU integrates back to the
// ground truth, route lengths match Table I.
#include <gtest/gtest.h>

#include <cmath>

#include "sequences/imu_sim.hpp"
#include "sequences/nuc.hpp"
#include "sequences/route.hpp"
#include "sequences/spec.hpp"
#include "sequences/trajectory.hpp"
#include "tests/support/test_support.hpp"

namespace vti::sequences {
namespace {

struct Fixture {
  SequenceSpec spec;
  Profile profile;
  Route route;
  PlatformTrajectory traj;
  Fixture(const std::string& name, const std::string& prof)
      : spec(scaled_spec(sequence_spec(name), profile_by_name(prof, name))),
        profile(profile_by_name(prof, name)),
        route(Route::build(spec)),
        traj(spec, profile, route, 7) {}
};

TEST(Trajectory, VelocityAndRatesMatchNumericDerivatives) {
  for (const char* name : {"DAY-OUT", "NIGHT-OUT"}) {  // wheeled and quadruped
    Fixture f(name, "quick");
    for (double t : {0.5, 2.2, 5.3, 9.9, 14.1}) {
      const BodyState s = f.traj.state(t);
      // d(position)/dt and d(velocity)/dt against central differences (via the shared helper).
      auto pos = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return f.traj.state(x[0]).T_w_b.translation(); };
      auto vel = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return f.traj.state(x[0]).v_w; };
      Eigen::VectorXd x(1);
      x[0] = t;
      EXPECT_TRUE(test::jacobians_match(s.v_w, test::numeric_jacobian(pos, x, 1e-5), 1e-6, 1e-4)) << name << " t=" << t;
      EXPECT_TRUE(test::jacobians_match(s.a_w, test::numeric_jacobian(vel, x, 1e-5), 1e-5, 1e-4)) << name << " t=" << t;
      // Body rate: R(t)^T R(t+h) = Exp(omega h) to first order (central version).
      const double h = 1e-5;
      const Mat3 Rm = f.traj.state(t - h).T_w_b.rotation(), Rp = f.traj.state(t + h).T_w_b.rotation();
      const Vec3 w_num = so3::log(Rm.transpose() * Rp) / (2 * h);
      EXPECT_LT((w_num - s.omega_b).norm(), 1e-6 + 1e-4 * s.omega_b.norm()) << name << " t=" << t;
    }
  }
}

// Integrates noise-free IMU samples from the true initial state and compares with the ground
// truth after 5 s. Between samples the signals are interpolated with Catmull-Rom cubics and
// integrated in 8 sub-steps, so that the integrator's own error stays far below the tolerance.
Vec3 catmull_rom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double s) {
  return 0.5 * ((2 * p1) + (-p0 + p2) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s * s + (-p0 + 3 * p1 - 3 * p2 + p3) * s * s * s);
}

TEST(Imu, NoiseFreeIntegrationReproducesGroundTruth) {
  for (const char* name : {"INOUT-TRANS", "TIR-NOISE-IN"}) {  // wheeled, quadruped
    Fixture f(name, "quick");
    ImuNoise noise;
    const ImuSimulation sim = simulate_imu(f.traj, 0, noise, 3, /*noise_free=*/true);
    const Vec3 g(0, 0, -noise.gravity);
    const size_t i0 = 600, n = 1000;  // from 3 s (moving) over 5 s at 200 Hz
    ASSERT_GT(sim.samples.size(), i0 + n + 2);
    Mat3 R = sim.groundtruth[i0].T_w_b.rotation();
    Vec3 p = sim.groundtruth[i0].T_w_b.translation(), v = sim.groundtruth[i0].v_w;
    const int sub = 8;
    for (size_t i = i0; i < i0 + n; ++i) {
      const double dt = (sim.samples[i + 1].t_ns - sim.samples[i].t_ns) * 1e-9, h = dt / sub;
      const auto& a = sim.samples;
      auto gyro = [&](double s) { return catmull_rom(a[i - 1].gyro, a[i].gyro, a[i + 1].gyro, a[i + 2].gyro, s); };
      auto acc = [&](double s) { return catmull_rom(a[i - 1].accel, a[i].accel, a[i + 1].accel, a[i + 2].accel, s); };
      for (int k = 0; k < sub; ++k) {
        const double s0 = static_cast<double>(k) / sub, s1 = static_cast<double>(k + 1) / sub;
        const Vec3 a0 = R * acc(s0) + g;
        const Mat3 R1 = R * so3::exp(gyro(0.5 * (s0 + s1)) * h);
        const Vec3 a1 = R1 * acc(s1) + g;
        p += v * h + (2 * a0 + a1) * h * h / 6.0;
        v += 0.5 * (a0 + a1) * h;
        R = R1;
      }
    }
    const auto& gt = sim.groundtruth[i0 + n];
    EXPECT_LT((p - gt.T_w_b.translation()).norm(), 0.003) << name;        // 3 mm after 5 s
    EXPECT_LT((v - gt.v_w).norm(), 0.002) << name;                         // 2 mm/s
    EXPECT_LT(so3::angle(R.transpose() * gt.T_w_b.rotation()) * 180 / M_PI, 0.01) << name;  // 0.01 deg
    // The platform really moved in that window (the test is not vacuous).
    EXPECT_GT((gt.T_w_b.translation() - sim.groundtruth[i0].T_w_b.translation()).norm(), 2.0) << name;
  }
}

TEST(Imu, NoiseMatchesTheConfiguredDensities) {
  Fixture f("DAY-OUT", "quick");
  ImuNoise noise;
  const ImuSimulation clean = simulate_imu(f.traj, 0, noise, 5, true);
  const ImuSimulation noisy = simulate_imu(f.traj, 0, noise, 5, false);
  // Differences of consecutive residuals remove the slowly varying bias: var = 2 sigma^2.
  double sg = 0, sa = 0;
  const size_t n = clean.samples.size() - 1;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 dg = (noisy.samples[i + 1].gyro - clean.samples[i + 1].gyro) - (noisy.samples[i].gyro - clean.samples[i].gyro);
    const Vec3 da = (noisy.samples[i + 1].accel - clean.samples[i + 1].accel) - (noisy.samples[i].accel - clean.samples[i].accel);
    sg += dg.squaredNorm(), sa += da.squaredNorm();
  }
  sg = std::sqrt(sg / (6.0 * n)), sa = std::sqrt(sa / (6.0 * n));
  EXPECT_NEAR(sg, noise.gyro_noise_density * std::sqrt(noise.rate_hz), 0.05 * sg);
  EXPECT_NEAR(sa, noise.accel_noise_density * std::sqrt(noise.rate_hz), 0.05 * sa);
  EXPECT_GT(noisy.groundtruth.back().gyro_bias.norm(), 0.0);
}

TEST(Spec, FullLengthsWithinTwoPercentOfTableOne) {
  for (const auto& name : sequence_names()) {
    Fixture f(name, "full");
    const double len = f.traj.travelled_length();
    EXPECT_NEAR(len, f.spec.table_length_m, 0.02 * f.spec.table_length_m) << name;
    EXPECT_NEAR(f.traj.cruise_speed(), 1.0, 0.15) << name;
  }
}

TEST(Spec, QuickRoutesAreTwentyToThirtyMetresAndKeepEveryFactor) {
  for (const auto& name : sequence_names()) {
    Fixture f(name, "quick");
    const double len = f.traj.travelled_length();
    EXPECT_GE(len, 20.0) << name;
    EXPECT_LE(len, 30.0) << name;
    const auto full = sequence_spec(name).challenges().to_json();
    EXPECT_EQ(f.spec.challenges().to_json(), full) << name;
  }
  // Table I rows.
  const auto c = sequence_spec("INOUT-TRANS").challenges();
  EXPECT_TRUE(c.outdoor && c.indoor && c.dark && c.glare && !c.fpn && !c.low_texture);
  const auto t = sequence_spec("TIR-NOISE-IN").challenges();
  EXPECT_TRUE(!t.outdoor && t.indoor && !t.dark && t.glare && t.fpn && t.low_texture);
}

TEST(Nuc, EveryProfileHasPausesAndOneFallsInAFastTurn) {
  double best_turn_nuc_rate = 0;
  for (const auto& name : sequence_names())
    for (const char* prof : {"smoke", "quick", "full"}) {
      Fixture f(name, prof);
      const auto nucs = schedule_nucs(f.profile, f.traj, 11);
      ASSERT_GE(nucs.size(), 1u) << name << " " << prof;
      double max_rate = 0;
      for (double t = 0; t < f.traj.duration_s(); t += 0.02) max_rate = std::max(max_rate, std::abs(f.traj.state(t).omega_b.z()));
      for (const auto& e : nucs) {
        EXPECT_GE(e.end_s - e.start_s, 0.5);
        EXPECT_LE(e.end_s - e.start_s, 1.5);
        if (!e.in_fast_turn) continue;
        // The pause covers the sequence's fastest turn.
        double peak = 0;
        for (double t = e.start_s; t < e.end_s; t += 0.02) peak = std::max(peak, std::abs(f.traj.state(t).omega_b.z()));
        EXPECT_GT(peak, 0.8 * max_rate) << name << " " << prof;
        if (std::string(prof) == "quick") best_turn_nuc_rate = std::max(best_turn_nuc_rate, peak);
      }
      if (std::string(prof) == "smoke") {
        EXPECT_LT(f.traj.duration_s(), 6.5) << name;
      }
    }
  EXPECT_GT(best_turn_nuc_rate, 0.3);  // rad/s: a fast turn in the default benchmark
}

}  // namespace
}  // namespace vti::sequences
