#pragma once
// What every stage of the estimator reads and none owns: the rig, the options, the mode, the IMU
// samples, and where to log and time. The facade owns all of it and outlives the stages.
#include "core/common/latency_stats.hpp"
#include "core/common/log.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"

namespace vti::estimator {

struct StageContext {
  const Rig& rig;
  const EstimatorOptions& o;
  Mode mode;
  const ImuBuffer& imu;
  Logger* log;
  LatencyRegistry* lat;  ///< null: no timing
};

}  // namespace vti::estimator
