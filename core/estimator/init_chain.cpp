#include "core/estimator/init_chain.hpp"

#include <algorithm>

namespace vti::estimator {

bool init_chain_inputs(const std::vector<InitLink>& chain, const std::vector<StampedPose>& poses, const SE3& T_b_c,
                       Timestamp span_ns, size_t min_keyframes, std::vector<imu::VisualKeyframe>* vk,
                       std::vector<imu::Preintegration>* pre) {
  if (chain.empty()) return false;
  const Timestamp t_min = chain.back().t_ns - span_ns;
  size_t first = chain.size() - 1;
  while (first > 0 && chain[first - 1].t_ns >= t_min && chain[first].preint &&
         chain[first].preint->t_start() == chain[first - 1].t_ns)
    --first;
  if (chain.size() - first < min_keyframes) return false;
  auto pose_at = [&](Timestamp t) -> const SE3* {
    auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const StampedPose& p, Timestamp x) { return p.t_ns < x; });
    return it != poses.end() && it->t_ns == t ? &it->T_w_b : nullptr;
  };
  std::vector<imu::VisualKeyframe> v;
  std::vector<imu::Preintegration> p;
  for (size_t i = first; i < chain.size(); ++i) {
    const SE3* T_w_b = pose_at(chain[i].t_ns);
    if (!T_w_b) return false;
    v.push_back({chain[i].t_ns, *T_w_b * T_b_c});
    if (i > first) p.push_back(*chain[i].preint);
  }
  *vk = std::move(v);
  *pre = std::move(p);
  return true;
}

}  // namespace vti::estimator
