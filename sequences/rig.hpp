#pragma once
// The sensor rig: two RGB cameras (cam0 left, cam1 right), two TIR cameras (cam2 left, cam3
// right) and the IMU (the body frame: x forward, y left, z up).
//
// Layout in the camera plane (x right, y down), seen from behind, all offsets in metres:
//
//        cam2 (-0.15,-0.26)    cam3 (0.15,-0.26)        TIR pair above
//   cam0 (0, 0)                      cam1 (0.30, 0)     RGB pair below
//
// cam0-cam1, cam2-cam3 and cam0-cam3 form an equilateral-style set of 0.30 m baselines
// (|cam0 cam3| = 0.3002 m), so RGB, TIR and cross-spectral stereo share the same geometry.
// Each camera has a small mounting rotation (< 0.6 deg) as a real rig would.
#include "core/geometry/calibration.hpp"
#include "sequences/spec.hpp"

namespace vti::sequences {

struct ImuNoise {
  // 3DM-GX5-25 class values in Kalibr units (FACTS.md H), the same ones written to imu.yaml.
  double gyro_noise_density = 1.5e-4;   ///< rad/s/sqrt(Hz)
  double gyro_random_walk = 1.0e-5;     ///< rad/s^2/sqrt(Hz)
  double accel_noise_density = 1.5e-3;  ///< m/s^2/sqrt(Hz)
  double accel_random_walk = 8.0e-5;    ///< m/s^3/sqrt(Hz)
  double rate_hz = 200.0;
  double gravity = 9.81;
  double initial_gyro_bias_sigma = 2e-3;   ///< rad/s, turn-on bias spread
  double initial_accel_bias_sigma = 2e-2;  ///< m/s^2
};

/// The rig at the profile's resolution (intrinsics scaled with image_scale).
Calibration make_rig(double image_scale, const ImuNoise& noise = {});

/// Full-resolution sizes.
constexpr int kRgbWidth = 640, kRgbHeight = 512, kTirWidth = 640, kTirHeight = 512;

}  // namespace vti::sequences
