// The sliding window's traced points: activated immature points (and cross-spectral priors) join
// their host keyframe, weighted by its SRW; a successful IMU initialisation moves the up-to-scale
// visual window into the metric world; metric priors are checked against the solved depths.
#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/error.hpp"

#include "core/estimator/window.hpp"

namespace vti::estimator {

int SlidingWindow::add_points(int kf_id, std::vector<MapPoint> points, int cap) {
  for (auto& kf : kfs_) {
    if (kf->id != kf_id) continue;
    // The cap holds per camera: each camera of a keyframe hosts its own share.
    std::array<int, 2> live{};
    for (const auto& p : kf->points) live[static_cast<size_t>(p.cam) % 2] += !p.dropped;
    int added = 0;
    for (auto& p : points) {
      int& n = live[static_cast<size_t>(p.cam) % 2];
      if (n >= cap) continue;
      kf->weighting[static_cast<size_t>(p.cam)].apply(&p.patch, o_.srw.max_point_weight);
      kf->points.push_back(std::move(p));
      ++n;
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
      if (!p.metric_prior) p.prior_sigma = 0;  // the IMU holds the scale from now on
    }
    if (kf.preint) kf.preint->repropagate(r.gyro_bias, r.accel_bias);
  }
  // The visual-only prior lives in the old frame and scale: rebuilt from here on. The oldest
  // keyframe's state prior is the new gauge (position, yaw) and bias prior.
  marg_factor_.reset();
  marg_blocks_.clear();
  first_prior_active_ = true;
  first_prior_mean_ = PriorMean{};  // taken from the metric state at the next solve
  imu_enabled_ = true;
}

const Keyframe* SlidingWindow::find(int kf_id) const {
  for (const auto& kf : kfs_)
    if (kf->id == kf_id) return kf.get();
  return nullptr;
}

int SlidingWindow::check_metric_priors(double max_sigmas) {
  // A wrong match disagrees alone; a window whose scale is off makes every prior disagree the same
  // way. So each prior is judged after the window's common ratio rho / rho_prior (the median over
  // its priors) is factored out: the priors that measure a scale error stay to correct it.
  auto judged = [](const MapPoint& p) {
    return !p.dropped && p.metric_prior && p.prior_sigma > 0 && p.good_residuals > 0 && p.rho > 0;
  };
  std::vector<double> log_ratio;
  for (const auto& kf : kfs_)
    for (const auto& p : kf->points)
      if (judged(p)) log_ratio.push_back(std::log(p.rho / p.rho_prior));
  double common = 1.0;
  if (static_cast<int>(log_ratio.size()) >= kMinPriorConsensus) {
    auto mid = log_ratio.begin() + static_cast<std::ptrdiff_t>(log_ratio.size() / 2);
    std::nth_element(log_ratio.begin(), mid, log_ratio.end());
    common = std::exp(*mid);
  }
  if (log_) log_->debug("priors check: {} judged, common rho/rho_prior {:.3f}", log_ratio.size(), common);
  int removed = 0;
  for (auto& kf : kfs_)
    for (auto& p : kf->points) {
      if (!judged(p)) continue;
      if (std::abs(p.rho - common * p.rho_prior) <= max_sigmas * common * p.prior_sigma) continue;
      p.prior_sigma = 0;  // the point stays, measured by its photometric residuals alone
      p.metric_prior = false;
      ++removed;
    }
  return removed;
}

}  // namespace vti::estimator
