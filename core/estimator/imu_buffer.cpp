#include "core/estimator/imu_buffer.hpp"

#include <algorithm>

namespace vti::estimator {

void ImuBuffer::add(const ImuSample& s) {
  std::lock_guard<std::mutex> lk(m_);
  if (!samples_.empty() && s.t_ns <= samples_.back().t_ns) return;
  samples_.push_back(s);
}

std::vector<ImuSample> ImuBuffer::slice(Timestamp t0, Timestamp t1) const {
  std::lock_guard<std::mutex> lk(m_);
  auto lo = std::lower_bound(samples_.begin(), samples_.end(), t0,
                             [](const ImuSample& s, Timestamp t) { return s.t_ns < t; });
  auto hi = std::upper_bound(samples_.begin(), samples_.end(), t1,
                             [](Timestamp t, const ImuSample& s) { return t < s.t_ns; });
  if (lo != samples_.begin()) --lo;
  if (hi != samples_.end()) ++hi;
  return std::vector<ImuSample>(lo, hi);
}

Timestamp ImuBuffer::longest_gap(Timestamp t0, Timestamp t1) const {
  std::lock_guard<std::mutex> lk(m_);
  if (samples_.empty()) return 0;
  Timestamp gap = std::max<Timestamp>(0, t1 - samples_.back().t_ns);
  // From the last sample at or before t0 to the first one after t1.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t0,
                             [](Timestamp t, const ImuSample& s) { return t < s.t_ns; });
  if (it != samples_.begin()) --it;
  for (; it + 1 != samples_.end() && it->t_ns <= t1; ++it) gap = std::max(gap, (it + 1)->t_ns - it->t_ns);
  return gap;
}

}  // namespace vti::estimator
