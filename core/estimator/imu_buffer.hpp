#pragma once
// The IMU samples received so far, shared by the frontend (prediction, gravity) and the backend
// (preintegration between keyframes). Appended by the caller's thread, read by both.
#include <mutex>
#include <vector>

#include "core/common/time.hpp"
#include "core/io/types.hpp"

namespace vti::estimator {

class ImuBuffer {
 public:
  /// Samples in time order; duplicates and out-of-order samples are ignored.
  void add(const ImuSample& s);
  /// The samples in [t0, t1] plus one neighbour on each side (for interpolation at t0 and t1).
  std::vector<ImuSample> slice(Timestamp t0, Timestamp t1) const;
  /// The longest interval without a sample that overlaps [t0, t1] (up to t1 when the stream has
  /// ended before it); 0 when no sample has arrived.
  Timestamp longest_gap(Timestamp t0, Timestamp t1) const;

 private:
  mutable std::mutex m_;
  std::vector<ImuSample> samples_;
};

}  // namespace vti::estimator
