// The frame prefetcher: order, the bound on frames read ahead, errors surfacing at their frame,
// and a clean stop with frames left unread.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "core/estimator/frame_prefetcher.hpp"

namespace vti::estimator {
namespace {

FrameSet frame(size_t i) {
  FrameSet f;
  f.t_ns = static_cast<Timestamp>(i) * 40'000'000;
  return f;
}

TEST(FramePrefetcher, DeliversEveryFrameInOrderThenEnds) {
  FramePrefetcher p([](size_t i) { return frame(i); }, 50, 3);
  for (size_t i = 0; i < 50; ++i) {
    auto f = p.next();
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->t_ns, frame(i).t_ns);
  }
  EXPECT_FALSE(p.next().has_value());
}

TEST(FramePrefetcher, NeverReadsMoreThanDepthAhead) {
  std::atomic<size_t> loaded{0};
  FramePrefetcher p(
      [&](size_t i) {
        ++loaded;
        return frame(i);
      },
      100, 4);
  // With nothing consumed the loader must stop at the bound.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(loaded.load(), 4u);
  EXPECT_EQ(p.buffered(), 4u);
  ASSERT_TRUE(p.next().has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(loaded.load(), 5u);
}

TEST(FramePrefetcher, LoadErrorIsRethrownAtItsFrame) {
  FramePrefetcher p(
      [](size_t i) {
        if (i == 3) throw std::runtime_error("cannot read frame 3");
        return frame(i);
      },
      10, 2);
  for (size_t i = 0; i < 3; ++i) ASSERT_TRUE(p.next().has_value());
  EXPECT_THROW(p.next(), std::runtime_error);
}

TEST(FramePrefetcher, StopsCleanlyWithFramesUnread) {
  std::atomic<size_t> loaded{0};
  {
    FramePrefetcher p(
        [&](size_t i) {
          ++loaded;
          return frame(i);
        },
        1000, 2);
    ASSERT_TRUE(p.next().has_value());
  }  // the destructor must join without loading the rest
  EXPECT_LE(loaded.load(), 4u);
}

}  // namespace
}  // namespace vti::estimator
