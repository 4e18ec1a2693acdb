#pragma once
// A tiny sequence in the extended ASL layout, written with the io writers inside a test: four
// 64x48 cameras (cam0/cam1 RGB radtan, cam2/cam3 14-bit TIR equidistant, all intrinsics and
// extrinsics distinct), 200 Hz IMU, exact ground truth and a "LiDAR" TUM file at the camera stamps.
// Stamps start at an EuRoC-sized epoch so that float-seconds round-off is exercised.
#include <string>
#include <vector>

#include "core/geometry/calibration.hpp"

namespace vti::test {

struct SyntheticSequence {
  std::string root;
  Calibration calib;
  std::vector<int64_t> stamps;      ///< RGB camera stamps
  std::vector<int64_t> tir_stamps;  ///< TIR stamps (two frames lost to a "NUC")
};

/// Writes the sequence under `root` (created). `frames` camera frames at 25 Hz.
SyntheticSequence write_synthetic_sequence(const std::string& root, int frames = 40);

}  // namespace vti::test
