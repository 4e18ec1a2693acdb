#pragma once
// What every stage of the estimator reads and none owns: the rig, the options, the mode, the IMU
// samples, and where to log and time. The facade owns all of it and outlives the stages.
#include "core/common/latency_stats.hpp"
#include "core/common/log.hpp"
#include "core/estimator/camera_stream.hpp"
#include "core/estimator/imu_buffer.hpp"
#include "core/estimator/options.hpp"
#include "core/estimator/stage_data.hpp"
#include "core/matching/matcher.hpp"

namespace vti::estimator {

struct StageContext {
  const Rig& rig;
  const EstimatorOptions& o;
  Mode mode;
  const ImuBuffer& imu;
  Logger* log;
  LatencyRegistry* lat;  ///< null: no timing
  /// Cross-spectral with priors: the rectified RGB-TIR pair the matcher works on (else null).
  std::shared_ptr<const matching::PairGeometry> pair_geometry = nullptr;
};

}  // namespace vti::estimator
