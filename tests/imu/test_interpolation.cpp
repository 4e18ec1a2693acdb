#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/imu/interpolation.hpp"

namespace vti::imu {
namespace {

std::vector<ImuSample> ramp(int n, Timestamp step) {
  std::vector<ImuSample> s(n);
  for (int k = 0; k < n; ++k) {
    s[k].t_ns = 1'403'715'523'912'140'000 + k * step;  // EuRoC-sized stamps: integer math matters
    s[k].gyro = Vec3(k, 2 * k, -k);
    s[k].accel = Vec3(9.81 + k, 0.5 * k, 1.0);
  }
  return s;
}

TEST(ImuInterpolation, LinearBetweenNeighbours) {
  const auto s = ramp(3, 5'000'000);
  const ImuSample m = interpolate(s[0], s[1], s[0].t_ns + 1'250'000);
  EXPECT_EQ(m.t_ns, s[0].t_ns + 1'250'000);
  EXPECT_NEAR(m.gyro.x(), 0.25, 1e-12);
  EXPECT_NEAR(m.gyro.y(), 0.5, 1e-12);
  EXPECT_NEAR(m.accel.x(), 9.81 + 0.25, 1e-12);
}

TEST(ImuInterpolation, SamplesBetweenStartAndEndExactlyAtImageStamps) {
  const auto s = ramp(20, 5'000'000);
  const Timestamp t0 = s[2].t_ns + 1'000'000, t1 = s[9].t_ns + 3'000'000;
  const auto out = samples_between(s, t0, t1);
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out.front().t_ns, t0);
  EXPECT_EQ(out.back().t_ns, t1);
  EXPECT_EQ(out.size(), 2u + 7u);  // s[3]..s[9] inside
  EXPECT_NEAR(out.front().gyro.x(), 2.2, 1e-12);
  EXPECT_NEAR(out.back().gyro.x(), 9.6, 1e-12);
  for (size_t k = 1; k < out.size(); ++k) EXPECT_GT(out[k].t_ns, out[k - 1].t_ns);
}

TEST(ImuInterpolation, ExactStampsAreNotDuplicated) {
  const auto s = ramp(10, 5'000'000);
  const auto out = samples_between(s, s[1].t_ns, s[4].t_ns);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0].t_ns, s[1].t_ns);
  EXPECT_EQ(out[3].t_ns, s[4].t_ns);
  EXPECT_EQ(out[3].gyro, s[4].gyro);
}

TEST(ImuInterpolation, UncoveredIntervalThrows) {
  const auto s = ramp(10, 5'000'000);
  EXPECT_FALSE(covers(s, s[0].t_ns - 1, s[3].t_ns));
  EXPECT_THROW(samples_between(s, s[0].t_ns - 1, s[3].t_ns), Error);
  EXPECT_THROW(samples_between(s, s[2].t_ns, s[9].t_ns + 1), Error);
  EXPECT_THROW(samples_between(s, s[3].t_ns, s[3].t_ns), Error);
  EXPECT_EQ(last_sample_at_or_before(s, s[0].t_ns - 1), -1);
  EXPECT_EQ(last_sample_at_or_before(s, s[3].t_ns), 3);
  EXPECT_EQ(last_sample_at_or_before(s, s[3].t_ns + 1), 3);
}

}  // namespace
}  // namespace vti::imu
