#include "core/imu/interpolation.hpp"

#include <algorithm>

#include "core/common/error.hpp"

namespace vti::imu {

ImuSample interpolate(const ImuSample& a, const ImuSample& b, Timestamp t) {
  ImuSample s;
  s.t_ns = t;
  if (b.t_ns == a.t_ns) {
    s.gyro = a.gyro;
    s.accel = a.accel;
    return s;
  }
  // Integer difference first, so stamps ~1e18 ns keep full precision.
  const double alpha = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  s.gyro = (1.0 - alpha) * a.gyro + alpha * b.gyro;
  s.accel = (1.0 - alpha) * a.accel + alpha * b.accel;
  return s;
}

long last_sample_at_or_before(const std::vector<ImuSample>& stream, Timestamp t) {
  auto it = std::upper_bound(stream.begin(), stream.end(), t,
                             [](Timestamp tt, const ImuSample& s) { return tt < s.t_ns; });
  return static_cast<long>(it - stream.begin()) - 1;
}

bool covers(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1) {
  return !stream.empty() && stream.front().t_ns <= t0 && stream.back().t_ns >= t1;
}

static ImuSample sample_at(const std::vector<ImuSample>& stream, Timestamp t) {
  const long k = last_sample_at_or_before(stream, t);
  if (stream[k].t_ns == t || k + 1 >= static_cast<long>(stream.size())) return stream[k];
  return interpolate(stream[k], stream[k + 1], t);
}

std::vector<ImuSample> samples_between(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1) {
  require(t1 > t0, "IMU interval must have t1 > t0 (got " + std::to_string(t0) + ", " + std::to_string(t1) + ")",
          {"", 0, "imu.t_ns"});
  require(covers(stream, t0, t1),
          "IMU stream does not cover [" + std::to_string(t0) + ", " + std::to_string(t1) + "] ns",
          {"", 0, "imu.t_ns"});
  std::vector<ImuSample> out;
  out.push_back(sample_at(stream, t0));
  long k = last_sample_at_or_before(stream, t0) + 1;
  for (; k < static_cast<long>(stream.size()) && stream[k].t_ns < t1; ++k)
    if (stream[k].t_ns > t0) out.push_back(stream[k]);
  out.push_back(sample_at(stream, t1));
  return out;
}

}  // namespace vti::imu
