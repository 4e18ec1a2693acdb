#pragma once
// Oracle diagnostics (`vti oracle`): the estimator's own measurement models evaluated at the
// generator's ground truth, to tell a model/calibration error from an optimisation error.
//   imu:      IMU factor residuals at the true states (pose, velocity, biases), whitened.
//   stereo:   the static-stereo depth search against the rendered depth, and the shift of the
//             right image (undistorted pinhole) that minimises the pattern residual at true depth.
//   temporal: direct alignment of a later frame against true depth, started at the true pose:
//             where it converges, relative to the true relative pose.
// Not in the hot path; reads the sequence's ground truth, which the estimator never does.
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/log.hpp"
#include "core/estimator/options.hpp"

namespace vti::estimator {

struct OracleOptions {
  double imu_interval_s = 0.4;  ///< keyframe-like preintegration interval
  int depth_stride = 4;         ///< use every n-th depth frame
  int frame_gap = 5;            ///< temporal pairs: target = reference + gap frames
  int max_points = 600;         ///< selected pixels per frame used
  bool stereo_depth = false;    ///< temporal pairs at the stereo search's depth instead of the true one
  double destripe_px = 0;       ///< > 0: remove the TIR column pattern at this scale first (experiment)
};

/// Runs the three checks, logs one line per item and returns a summary.
nlohmann::json run_oracle(const std::string& sequence_dir, const EstimatorOptions& options, const OracleOptions& oo,
                          Logger& log);

}  // namespace vti::estimator
