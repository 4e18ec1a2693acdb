#pragma once
// The rig calibration: cameras with their extrinsics in the body frame, and the IMU noise model.
// The body frame is the IMU frame (as in Kalibr, OpenVINS, Basalt).
#include <optional>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"
#include "core/geometry/radiometry.hpp"

namespace vti {

enum class Modality { kRgb, kThermal };

struct CameraCalibration {
  std::string label;          ///< "cam0" .. "cam3"
  CameraModel model;
  SE3 T_b_c;                  ///< camera in body (IMU) frame; Kalibr's T_cam_imu is T_b_c.inverse()
  Modality modality = Modality::kRgb;
  int bit_depth = 8;          ///< 8 for RGB, 14 for TIR counts stored in 16-bit PNG
  double rate_hz = 25.0;
  int64_t time_offset_ns = 0; ///< t_imu = t_cam + time_offset_ns (Kalibr timeshift_cam_imu)
  /// TIR only: counts -> apparent temperature; absent = the camera's counts are uncalibrated.
  std::optional<PlanckRadiometry> radiometric;
};

struct ImuCalibration {
  double gyro_noise_density = 1.6968e-4;   ///< rad/s/sqrt(Hz)
  double gyro_random_walk = 1.9393e-5;     ///< rad/s^2/sqrt(Hz)
  double accel_noise_density = 2.0e-3;     ///< m/s^2/sqrt(Hz)
  double accel_random_walk = 3.0e-3;       ///< m/s^3/sqrt(Hz)
  double rate_hz = 200.0;
  double gravity_magnitude = 9.81;
};

struct Calibration {
  std::vector<CameraCalibration> cameras;
  ImuCalibration imu;

  const CameraCalibration& camera(const std::string& label) const {
    for (const auto& c : cameras)
      if (c.label == label) return c;
    throw Error("calibration has no camera '" + label + "'");
  }
  bool has_camera(const std::string& label) const {
    for (const auto& c : cameras)
      if (c.label == label) return true;
    return false;
  }
};

}  // namespace vti
