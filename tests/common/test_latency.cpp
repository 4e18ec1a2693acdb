#include <gtest/gtest.h>

#include <thread>

#include "core/common/latency_stats.hpp"

namespace vti {

TEST(Latency, SummaryMatchesHandComputedValues) {
  const auto s = summarize_latency({5, 1, 4, 2, 3});
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean_ms, 3.0);
  EXPECT_DOUBLE_EQ(s.median_ms, 3.0);
  EXPECT_DOUBLE_EQ(s.max_ms, 5.0);
  EXPECT_DOUBLE_EQ(s.p95_ms, 4.8);  // numpy.percentile([1..5], 95, 'linear')
}

TEST(Latency, ScopedTimerRecordsIntoRegistry) {
  LatencyRegistry reg;
  {
    ScopedTimer t(reg, "work");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const auto samples = reg.samples("work");
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_GE(samples[0], 1.5);
  const auto j = reg.to_json();
  EXPECT_TRUE(j.contains("work"));
  EXPECT_EQ(j["work"]["count"], 1);
}

TEST(Latency, ThreadCpuTimerCountsWorkNotSleep) {
  LatencyRegistry reg;
  {
    ScopedThreadCpuTimer t(reg, "cpu");
    std::this_thread::sleep_for(std::chrono::milliseconds(30));  // no CPU
    volatile double x = 0;
    const double t0 = thread_cpu_ms();
    while (thread_cpu_ms() - t0 < 5.0) x = x + 1.0;  // about 5 ms of CPU
  }
  const auto samples = reg.samples("cpu");
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_GE(samples[0], 5.0);
  EXPECT_LT(samples[0], 25.0);  // the 30 ms asleep are not CPU time
}

}  // namespace vti
