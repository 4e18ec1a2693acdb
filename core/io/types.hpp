#pragma once
// Plain records read from (and written to) the ASL/EuRoC layout.
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/lie.hpp"

namespace vti {

struct ImageRecord {
  int64_t t_ns = 0;
  std::string path;  ///< absolute or relative to the process; already joined with the data/ folder
};

struct ImuSample {
  int64_t t_ns = 0;
  Vec3 gyro = Vec3::Zero();   ///< w_RS_S [rad/s], in the IMU (body) frame
  Vec3 accel = Vec3::Zero();  ///< a_RS_S [m/s^2], specific force in the IMU frame
};

/// One row of state_groundtruth_estimate0/data.csv.
struct GroundTruthState {
  int64_t t_ns = 0;
  SE3 T_w_b;
  Vec3 v_w = Vec3::Zero();
  Vec3 gyro_bias = Vec3::Zero();
  Vec3 accel_bias = Vec3::Zero();
};

/// One row of cam*/exposure.csv ("#timestamp [ns],exposure_us,gain").
struct ExposureRecord {
  int64_t t_ns = 0;
  double exposure_us = 0;
  double gain = 1;
};

/// One row of cam2|3/nuc.csv ("#start [ns],end [ns]"): a pause of the thermal stream.
struct NucEvent {
  int64_t start_ns = 0;
  int64_t end_ns = 0;
};

}  // namespace vti
