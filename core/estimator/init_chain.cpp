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

bool keep_window_states(const std::vector<Timestamp>& chain_t, const std::vector<Timestamp>& window_t,
                        imu::ImuInitResult* r) {
  if (r->T_w_b.size() != chain_t.size() || r->velocities_w.size() != chain_t.size()) return false;
  std::vector<SE3> T;
  std::vector<Vec3> v;
  for (Timestamp t : window_t) {
    const auto it = std::find(chain_t.begin(), chain_t.end(), t);
    if (it == chain_t.end()) return false;
    const size_t i = static_cast<size_t>(it - chain_t.begin());
    T.push_back(r->T_w_b[i]);
    v.push_back(r->velocities_w[i]);
  }
  r->T_w_b = std::move(T);
  r->velocities_w = std::move(v);
  return true;
}

}  // namespace vti::estimator
