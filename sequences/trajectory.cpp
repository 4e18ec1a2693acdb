#include "sequences/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "sequences/noise.hpp"

namespace vti::sequences {

namespace {
constexpr double kKnot = 0.1;  // B-spline knot spacing [s]
constexpr double kDeg = M_PI / 180.0;

// Quintic smootherstep and its integral: the speed ramps are C2, so the acceleration is C1.
double smoother(double x) { return x * x * x * (x * (6 * x - 15) + 10); }
double smoother_d(double x) { return 30 * x * x * (x - 1) * (x - 1); }
double smoother_dd(double x) { return 60 * x * (2 * x * x - 3 * x + 1); }
double smoother_int(double x) { return x * x * x * x * (x * (x - 3) + 2.5); }
}  // namespace

void ScalarBSpline::eval(double t, double* f, double* df, double* ddf) const {
  const int n_seg = static_cast<int>(c_.size()) - 3;
  double u = t / h_;
  int i = static_cast<int>(std::floor(u));
  i = std::clamp(i, 0, n_seg - 1);
  u -= i;
  const double u2 = u * u, u3 = u2 * u;
  const double p0 = c_[i], p1 = c_[i + 1], p2 = c_[i + 2], p3 = c_[i + 3];
  // Uniform cubic B-spline basis (1/6)[(1-u)^3, 3u^3-6u^2+4, -3u^3+3u^2+3u+1, u^3].
  *f = ((1 - u) * (1 - u) * (1 - u) * p0 + (3 * u3 - 6 * u2 + 4) * p1 + (-3 * u3 + 3 * u2 + 3 * u + 1) * p2 +
        u3 * p3) / 6.0;
  *df = ((-3 * (1 - u) * (1 - u)) * p0 + (9 * u2 - 12 * u) * p1 + (-9 * u2 + 6 * u + 3) * p2 + 3 * u2 * p3) /
        (6.0 * h_);
  *ddf = ((6 * (1 - u)) * p0 + (18 * u - 12) * p1 + (-18 * u + 6) * p2 + 6 * u * p3) / (6.0 * h_ * h_);
}

PlatformTrajectory::PlatformTrajectory(const SequenceSpec& spec, const Profile& profile, const Route& route,
                                       uint64_t seed) {
  v_cruise_ = spec.speed_mps;
  static_s_ = profile.static_s;
  ramp_s_ = profile.ramp_s;
  route_length_ = route.length();
  // Two ramps cover v*ramp of distance together; the rest is cruise.
  cruise_s_ = std::max(0.0, (route_length_ - v_cruise_ * ramp_s_) / v_cruise_);
  duration_s_ = static_s_ + 2 * ramp_s_ + cruise_s_ + 0.5;
  if (profile.max_duration_s > 0) duration_s_ = std::min(duration_s_, profile.max_duration_s);
  z0_ = spec.platform == Platform::kWheeled ? 0.70 : 0.55;

  // Control points: the route sampled at knot times; three extra on each side for the support.
  const int n = static_cast<int>(std::ceil(duration_s_ / kKnot)) + 4;
  std::vector<double> cx, cy, cyaw;
  for (int i = 0; i < n; ++i) {
    const double t = (i - 1) * kKnot;
    double s, v, a;
    speed(std::max(0.0, t), &s, &v, &a);
    const RoutePoint p = route.at(s);
    cx.push_back(p.xy.x());
    cy.push_back(p.xy.y());
    cyaw.push_back(p.heading);
  }
  x_ = ScalarBSpline(cx, kKnot);
  y_ = ScalarBSpline(cy, kKnot);
  yaw_ = ScalarBSpline(cyaw, kKnot);

  // Platform motion beyond the path. Phases come from the seed; amplitudes from the platform.
  SeqRng rng(hash_combine(seed, 0x7A1));
  auto w = [&](double amp, double hz) { return Wiggle{amp, 2 * M_PI * hz, rng.uniform(0, 2 * M_PI)}; };
  if (spec.platform == Platform::kQuadruped) {
    const double gait = 2.0;  // trot cycle [Hz]: the body bounces twice per cycle
    z_w_ = {w(0.010, 2 * gait), w(0.0015, 11.3), w(0.0008, 17.1)};
    roll_w_ = {w(1.5 * kDeg, gait), w(0.15 * kDeg, 13.7)};
    pitch_w_ = {w(0.8 * kDeg, 2 * gait), w(0.12 * kDeg, 9.1)};
    yaw_w_ = {w(0.6 * kDeg, gait)};
  } else {
    z_w_ = {w(0.002, 3.1), w(0.0008, 12.7)};
    roll_w_ = {w(0.10 * kDeg, 1.7), w(0.05 * kDeg, 9.3)};
    pitch_w_ = {w(0.15 * kDeg, 2.3), w(0.04 * kDeg, 11.9)};
    yaw_w_ = {w(0.05 * kDeg, 1.3)};
  }
}

void PlatformTrajectory::speed(double t, double* s, double* v, double* a) const {
  const double t1 = static_s_, t2 = t1 + ramp_s_, t3 = t2 + cruise_s_, t4 = t3 + ramp_s_;
  const double d_ramp = 0.5 * v_cruise_ * ramp_s_;
  if (t <= t1) {
    *s = 0, *v = 0, *a = 0;
  } else if (t < t2) {
    const double x = (t - t1) / ramp_s_;
    *s = v_cruise_ * ramp_s_ * smoother_int(x);
    *v = v_cruise_ * smoother(x);
    *a = v_cruise_ * smoother_d(x) / ramp_s_;
  } else if (t < t3) {
    *s = d_ramp + v_cruise_ * (t - t2), *v = v_cruise_, *a = 0;
  } else if (t < t4) {
    const double x = (t - t3) / ramp_s_;
    *s = d_ramp + v_cruise_ * cruise_s_ + v_cruise_ * ramp_s_ * (x - smoother_int(x));
    *v = v_cruise_ * (1 - smoother(x));
    *a = -v_cruise_ * smoother_d(x) / ramp_s_;
  } else {
    *s = 2 * d_ramp + v_cruise_ * cruise_s_, *v = 0, *a = 0;
  }
}

double PlatformTrajectory::route_s(double t) const {
  double s, v, a;
  speed(std::clamp(t, 0.0, duration_s_), &s, &v, &a);
  return s;
}

double PlatformTrajectory::envelope(double t, double* d1, double* d2) const {
  const double t1 = static_s_, t2 = t1 + ramp_s_, t3 = t2 + cruise_s_, t4 = t3 + ramp_s_;
  *d1 = 0, *d2 = 0;
  if (t <= t1 || t >= t4) return 0;
  if (t < t2) {
    const double x = (t - t1) / ramp_s_;
    *d1 = smoother_d(x) / ramp_s_;
    *d2 = smoother_dd(x) / (ramp_s_ * ramp_s_);
    return smoother(x);
  }
  if (t < t3) return 1;
  const double x = (t - t3) / ramp_s_;
  *d1 = -smoother_d(x) / ramp_s_;
  *d2 = -smoother_dd(x) / (ramp_s_ * ramp_s_);
  return 1 - smoother(x);
}

void PlatformTrajectory::wiggle(const std::vector<Wiggle>& w, double t, double m, double m1, double m2, double* f,
                                double* df, double* ddf) {
  double g = 0, g1 = 0, g2 = 0;
  for (const auto& k : w) {
    const double sn = std::sin(k.omega * t + k.phase), cs = std::cos(k.omega * t + k.phase);
    g += k.amplitude * sn;
    g1 += k.amplitude * k.omega * cs;
    g2 -= k.amplitude * k.omega * k.omega * sn;
  }
  *f = m * g;
  *df = m1 * g + m * g1;
  *ddf = m2 * g + 2 * m1 * g1 + m * g2;
}

BodyState PlatformTrajectory::state(double t) const {
  t = std::clamp(t, 0.0, duration_s_);
  double m1, m2;
  const double m = envelope(t, &m1, &m2);
  double x, dx, ddx, y, dy, ddy, psi0, dpsi0, ddpsi0;
  x_.eval(t, &x, &dx, &ddx);
  y_.eval(t, &y, &dy, &ddy);
  yaw_.eval(t, &psi0, &dpsi0, &ddpsi0);
  double z, dz, ddz, phi, dphi, ddphi, th, dth, ddth, psiw, dpsiw, ddpsiw;
  wiggle(z_w_, t, m, m1, m2, &z, &dz, &ddz);
  wiggle(roll_w_, t, m, m1, m2, &phi, &dphi, &ddphi);
  wiggle(pitch_w_, t, m, m1, m2, &th, &dth, &ddth);
  wiggle(yaw_w_, t, m, m1, m2, &psiw, &dpsiw, &ddpsiw);
  const double psi = psi0 + psiw, dpsi = dpsi0 + dpsiw;

  BodyState s;
  const Mat3 R = (Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(th, Vec3::UnitY()) *
                  Eigen::AngleAxisd(phi, Vec3::UnitX()))
                     .toRotationMatrix();
  s.T_w_b = SE3(R, Vec3(x, y, z0_ + z));
  s.v_w = Vec3(dx, dy, dz);
  s.a_w = Vec3(ddx, ddy, ddz);
  // Body rates of R = Rz(psi) Ry(theta) Rx(phi).
  s.omega_b = Vec3(dphi - dpsi * std::sin(th), dth * std::cos(phi) + dpsi * std::sin(phi) * std::cos(th),
                   -dth * std::sin(phi) + dpsi * std::cos(phi) * std::cos(th));
  return s;
}

double PlatformTrajectory::travelled_length() const {
  double len = 0;
  // Horizontal length: the route length, without the gait's vertical bobbing.
  Vec2 prev = state(0).T_w_b.translation().head<2>();
  for (double t = 0.01; t <= duration_s_; t += 0.01) {
    const Vec2 p = state(t).T_w_b.translation().head<2>();
    len += (p - prev).norm();
    prev = p;
  }
  return len;
}

}  // namespace vti::sequences
