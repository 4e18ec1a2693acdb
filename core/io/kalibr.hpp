#pragma once
// Kalibr calibration files: camchain-imucam.yaml (cam0..camN: camera_model, intrinsics,
// distortion_model, distortion_coeffs, resolution, T_cam_imu, timeshift_cam_imu) and imu.yaml
// (imu0: noise densities, random walks, update_rate). Our sequences add two optional keys per
// camera, `modality: rgb|tir` and `bit_depth`, which other Kalibr readers ignore.
#include <string>

#include "core/geometry/calibration.hpp"

namespace vti::io {

/// Missing fields, unknown camera/distortion models and malformed matrices are errors naming
/// the file and the key (e.g. "cam1.intrinsics").
Calibration read_kalibr(const std::string& camchain_path, const std::string& imu_path);
void write_kalibr(const std::string& camchain_path, const std::string& imu_path, const Calibration& calib);

/// ASL sensor.yaml per camera folder (T_BS, intrinsics, distortion), as in EuRoC mav0/cam0.
CameraCalibration read_asl_camera_yaml(const std::string& sensor_yaml, const std::string& label);
void write_asl_camera_yaml(const std::string& sensor_yaml, const CameraCalibration& cam);

/// ASL imu0/sensor.yaml (noise densities, random walks, rate_hz), as in EuRoC mav0/imu0.
ImuCalibration read_asl_imu_yaml(const std::string& sensor_yaml);

}  // namespace vti::io
