// The sliding window's monocular start: activated immature points join their host keyframe, and
// a successful IMU initialisation moves the up-to-scale visual window into the metric world.
#include <algorithm>

#include "core/common/error.hpp"

#include "core/estimator/window.hpp"

namespace vti::estimator {

int SlidingWindow::add_points(int kf_id, std::vector<MapPoint> points, int cap) {
  for (auto& kf : kfs_) {
    if (kf->id != kf_id) continue;
    int live = 0;
    for (const auto& p : kf->points) live += !p.dropped;
    int added = 0;
    for (auto& p : points) {
      if (live + added >= cap) break;
      kf->points.push_back(std::move(p));
      ++added;
    }
    return added;
  }
  return 0;  // the host left the window meanwhile
}

void SlidingWindow::apply_metric(const imu::ImuInitResult& r) {
  require(r.T_w_b.size() == kfs_.size() && r.velocities_w.size() == kfs_.size(), "apply_metric: one state per keyframe");
  for (size_t i = 0; i < kfs_.size(); ++i) {
    Keyframe& kf = *kfs_[i];
    kf.pose = backend::se3_to_block(r.T_w_b[i]);
    kf.speed_bias.head<3>() = r.velocities_w[i];
    kf.speed_bias.segment<3>(3) = r.gyro_bias;
    kf.speed_bias.tail<3>() = r.accel_bias;
    // Depth scales with the map: rho_metric = rho_visual / s.
    for (auto& p : kf.points) {
      p.rho /= r.scale;
      p.prior_sigma = 0;  // the IMU holds the scale from now on
    }
    if (kf.preint) kf.preint->repropagate(r.gyro_bias, r.accel_bias);
  }
  // The visual-only prior lives in the old frame and scale: rebuilt from here on. The oldest
  // keyframe's state prior is the new gauge (position, yaw) and bias prior.
  marg_factor_.reset();
  marg_blocks_.clear();
  first_prior_active_ = true;
  imu_enabled_ = true;
}

}  // namespace vti::estimator
