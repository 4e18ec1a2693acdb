#pragma once
// Stamped poses, the currency between the estimator, the readers and the evaluation.
#include <cstdint>
#include <vector>

#include "core/geometry/lie.hpp"

namespace vti {

struct StampedPose {
  int64_t t_ns = 0;
  SE3 T_w_b;  ///< body (IMU) pose in the world frame
};

using Trajectory = std::vector<StampedPose>;

}  // namespace vti
