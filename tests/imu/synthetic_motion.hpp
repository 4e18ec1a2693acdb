#pragma once
// A smooth analytic trajectory (sums of sinusoids) with exact body-frame gyro and accelerometer
// readings, for noise-free preintegration tests. R(t) = Exp(phi(t)) so that the body angular
// rate is exactly Jr(phi) phi'(t); the specific force is R^T (p''(t) - g).
#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/lie.hpp"
#include "core/io/types.hpp"

namespace vti::test {

struct SyntheticMotion {
  double g = 9.81;
  // p_i(t) = sum_k A_ik sin(w_ik t + c_ik) + linear drift; phi_i(t) likewise.
  double pa[3][2] = {{1.0, 0.3}, {0.8, 0.2}, {0.3, 0.1}};
  double pw[3][2] = {{0.9, 2.3}, {1.1, 1.7}, {0.7, 2.9}};
  double pc[3][2] = {{0.1, 0.5}, {1.2, 0.3}, {2.0, 0.9}};
  double ra[3][2] = {{0.3, 0.1}, {0.25, 0.08}, {0.6, 0.15}};
  double rw[3][2] = {{0.8, 2.1}, {1.3, 1.9}, {0.5, 2.7}};
  double rc[3][2] = {{0.2, 1.0}, {0.7, 0.4}, {1.5, 2.2}};
  Vec3 drift = Vec3(0.5, -0.2, 0.05);

  Vec3 position(double t) const {
    Vec3 p = drift * t;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) p[i] += pa[i][k] * std::sin(pw[i][k] * t + pc[i][k]);
    return p;
  }
  Vec3 velocity(double t) const {
    Vec3 v = drift;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) v[i] += pa[i][k] * pw[i][k] * std::cos(pw[i][k] * t + pc[i][k]);
    return v;
  }
  Vec3 acceleration(double t) const {
    Vec3 a = Vec3::Zero();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) a[i] -= pa[i][k] * pw[i][k] * pw[i][k] * std::sin(pw[i][k] * t + pc[i][k]);
    return a;
  }
  Vec3 phi(double t) const {
    Vec3 p = Vec3::Zero();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) p[i] += ra[i][k] * std::sin(rw[i][k] * t + rc[i][k]);
    return p;
  }
  Vec3 phi_dot(double t) const {
    Vec3 p = Vec3::Zero();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 2; ++k) p[i] += ra[i][k] * rw[i][k] * std::cos(rw[i][k] * t + rc[i][k]);
    return p;
  }
  Mat3 rotation(double t) const { return so3::exp(phi(t)); }
  SE3 pose(double t) const { return SE3(rotation(t), position(t)); }
  Vec3 gyro(double t) const { return so3::right_jacobian(phi(t)) * phi_dot(t); }
  Vec3 accel(double t) const { return rotation(t).transpose() * (acceleration(t) - Vec3(0, 0, -g)); }

  /// Samples at rate_hz over [t0, t1] seconds (stamps in ns from 0), with biases added
  /// (measured = true + bias) and optional white noise of the given discrete std.
  std::vector<ImuSample> samples(double t0, double t1, double rate_hz, const Vec3& bg = Vec3::Zero(),
                                 const Vec3& ba = Vec3::Zero(), double gyro_std = 0, double accel_std = 0,
                                 unsigned seed = 1) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> nd(0.0, 1.0);
    std::vector<ImuSample> out;
    const int64_t step = static_cast<int64_t>(std::llround(1e9 / rate_hz));
    const int64_t n0 = static_cast<int64_t>(std::ceil(t0 * 1e9 / step - 1e-9));
    for (int64_t k = n0; k * step <= static_cast<int64_t>(std::llround(t1 * 1e9)); ++k) {
      ImuSample s;
      s.t_ns = k * step;
      const double t = s.t_ns * 1e-9;
      s.gyro = gyro(t) + bg;
      s.accel = accel(t) + ba;
      if (gyro_std > 0) s.gyro += gyro_std * Vec3(nd(rng), nd(rng), nd(rng));
      if (accel_std > 0) s.accel += accel_std * Vec3(nd(rng), nd(rng), nd(rng));
      out.push_back(s);
    }
    return out;
  }
};

}  // namespace vti::test
