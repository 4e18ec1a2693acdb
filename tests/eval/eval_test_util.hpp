#pragma once
// Builders for synthetic trajectories used across the evaluation tests.
#include <cmath>
#include <string>

#include "core/io/tum.hpp"
#include "eval/trajectory_data.hpp"

namespace vti::eval::test {

/// n poses at `rate_hz` from t0, on a helix (non-degenerate for alignment), orientation turning.
inline Trajectory helix(int n, double rate_hz = 10.0, int64_t t0_ns = 1'000'000'000'000LL) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    const Vec3 p(3.0 * std::cos(a), 2.0 * std::sin(a), 0.02 * i);
    const Quat q = so3::exp_quat(Vec3(0.1 * std::sin(a), 0.05, a));
    t.push_back({t0_ns + static_cast<int64_t>(std::llround(i * 1e9 / rate_hz)), SE3(q, p)});
  }
  return t;
}

inline Trajectory transformed(const Trajectory& in, const SE3& T_new_old) {
  Trajectory out = in;
  for (auto& p : out) p.T_w_b = T_new_old * p.T_w_b;
  return out;
}

inline std::string write_temp_tum(const std::string& dir, const std::string& name, const Trajectory& t) {
  const std::string path = dir + "/" + name;
  io::write_tum(path, t);
  return path;
}

}  // namespace vti::eval::test
