#pragma once
// IMU samples at arbitrary stamps (image times), by linear interpolation between neighbours.
// DM-VIO needs an IMU sample at every image stamp; we create it here instead of asking the data.
#include <vector>

#include "core/common/time.hpp"
#include "core/io/types.hpp"

namespace vti::imu {

/// Linear interpolation of gyro and accel between a and b at t (a.t_ns <= t <= b.t_ns).
ImuSample interpolate(const ImuSample& a, const ImuSample& b, Timestamp t);

/// Index of the last sample with t_ns <= t, or -1 when t precedes the stream.
long last_sample_at_or_before(const std::vector<ImuSample>& stream, Timestamp t);

/// True when the stream has samples at or before t0 and at or after t1.
bool covers(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1);

/// The samples strictly inside (t0, t1), preceded by the sample at t0 and followed by the one at
/// t1 (interpolated unless present exactly). Throws vti::Error if the stream does not cover
/// [t0, t1] or t1 <= t0.
std::vector<ImuSample> samples_between(const std::vector<ImuSample>& stream, Timestamp t0, Timestamp t1);

}  // namespace vti::imu
