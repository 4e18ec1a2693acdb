#pragma once
// The cameras in use (chosen by label) as pinhole models after undistortion, with extrinsics.
#include <string>
#include <vector>

#include "core/estimator/options.hpp"
#include "core/geometry/calibration.hpp"
#include "core/imu/preintegration.hpp"
#include "core/photometric/undistorter.hpp"

namespace vti::estimator {

struct RigCamera {
  std::string label;
  CameraModel K;  ///< pinhole, level 0
  SE3 T_b_c;
  Modality modality = Modality::kRgb;
  int bit_depth = 8;
  photometric::Undistorter undistorter;
};

struct Rig {
  std::vector<RigCamera> cams;
  imu::ImuNoise noise;
  bool stereo() const { return cams.size() > 1; }
  /// T_c1_c0: the right camera seen from the left one.
  SE3 T_c1_c0() const { return cams[1].T_b_c.inverse() * cams[0].T_b_c; }
};

/// Errors name the missing camera label and the config key.
Rig make_rig(const Calibration& calib, const SensorOptions& sensors, double noise_scale = 1.0);

}  // namespace vti::estimator
