#pragma once
// The platform's continuous-time trajectory: a uniform cubic B-spline (C2) through the route
// sampled by a smooth speed profile, plus gait bobbing, roll and vibration as C-infinity terms
// faded in with the speed. Everything has analytic derivatives, so the IMU sees exactly the
// motion the cameras see.
#include <vector>

#include "core/common/time.hpp"
#include "core/geometry/lie.hpp"
#include "sequences/route.hpp"
#include "sequences/spec.hpp"

namespace vti::sequences {

struct BodyState {
  SE3 T_w_b;
  Vec3 v_w = Vec3::Zero();      ///< velocity in the world
  Vec3 a_w = Vec3::Zero();      ///< acceleration in the world (no gravity)
  Vec3 omega_b = Vec3::Zero();  ///< angular velocity in the body frame
};

/// Uniform cubic B-spline over scalar control values with spacing h, starting at t = 0.
class ScalarBSpline {
 public:
  ScalarBSpline() = default;
  /// Control value i sits at knot time (i - 1) * h, so the curve is defined on [0, (n-3) h).
  ScalarBSpline(std::vector<double> control, double h) : c_(std::move(control)), h_(h) {}
  /// Value and first two time derivatives.
  void eval(double t, double* f, double* df, double* ddf) const;

 private:
  std::vector<double> c_;
  double h_ = 0.1;
};

/// A sum of sinusoids, scaled by an envelope that is zero at rest.
struct Wiggle {
  double amplitude, omega, phase;
};

class PlatformTrajectory {
 public:
  PlatformTrajectory(const SequenceSpec& spec, const Profile& profile, const Route& route, uint64_t seed);

  double duration_s() const { return duration_s_; }
  /// State at t seconds after the start (clamped to [0, duration]).
  BodyState state(double t) const;
  /// Arc length along the route travelled by time t (for segment lookup).
  double route_s(double t) const;
  /// Horizontal length travelled by the body, summed over 10 ms steps.
  double travelled_length() const;
  /// Mean speed while moving.
  double cruise_speed() const { return v_cruise_; }

 private:
  void speed(double t, double* s, double* v, double* a) const;  // arc length, speed, acceleration
  double envelope(double t, double* d1, double* d2) const;       // v/v_cruise and its derivatives
  static void wiggle(const std::vector<Wiggle>& w, double t, double m, double m1, double m2, double* f,
                     double* df, double* ddf);

  double v_cruise_ = 1.0, static_s_ = 1.0, ramp_s_ = 2.0, cruise_s_ = 0.0, route_length_ = 0;
  double duration_s_ = 0, z0_ = 0.6;
  ScalarBSpline x_, y_, yaw_;
  std::vector<Wiggle> z_w_, roll_w_, pitch_w_, yaw_w_;
};

}  // namespace vti::sequences
