// BoundedQueue: FIFO order, the capacity bound (blocking, non-blocking and evicting pushes),
// close() waking a waiting consumer and failing pushes, and draining after close.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "core/common/bounded_queue.hpp"

namespace vti {
namespace {

using namespace std::chrono_literals;

TEST(BoundedQueue, KeepsOrderAcrossThreads) {
  BoundedQueue<int> q(3);
  std::thread producer([&] {
    for (int i = 0; i < 200; ++i) ASSERT_TRUE(q.push(i));
    q.close();
  });
  int expected = 0;
  while (auto v = q.pop()) {
    EXPECT_EQ(*v, expected);
    ++expected;
    EXPECT_LE(q.size(), 3u);
  }
  producer.join();
  EXPECT_EQ(expected, 200);
}

TEST(BoundedQueue, PushWaitsForRoomAndTryPushDoesNot) {
  BoundedQueue<int> q(2);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_FALSE(q.try_push(3));  // full
  EXPECT_EQ(q.size(), 2u);
  std::atomic<bool> pushed{false};
  std::thread producer([&] {
    q.push(3);
    pushed = true;
  });
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(pushed.load()) << "push() must wait while the queue is full";
  EXPECT_EQ(*q.pop(), 1);
  producer.join();
  EXPECT_TRUE(pushed.load());
  EXPECT_EQ(*q.pop(), 2);
  EXPECT_EQ(*q.pop(), 3);
  EXPECT_FALSE(q.try_pop().has_value());
}

TEST(BoundedQueue, EvictingPushDropsTheOldest) {
  BoundedQueue<int> q(2);
  EXPECT_FALSE(q.push_evicting(1).has_value());
  EXPECT_FALSE(q.push_evicting(2).has_value());
  const auto evicted = q.push_evicting(3);
  ASSERT_TRUE(evicted.has_value());
  EXPECT_EQ(*evicted, 1);
  EXPECT_EQ(*q.pop(), 2);
  EXPECT_EQ(*q.pop(), 3);
}

TEST(BoundedQueue, CloseWakesAWaitingConsumer) {
  BoundedQueue<int> q(1);
  std::atomic<bool> returned{false};
  std::optional<int> got = 7;
  std::thread consumer([&] {
    got = q.pop();
    returned = true;
  });
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(returned.load()) << "pop() must wait on an empty open queue";
  q.close();
  consumer.join();
  EXPECT_TRUE(returned.load());
  EXPECT_FALSE(got.has_value());
}

TEST(BoundedQueue, CloseWakesAWaitingProducerAndFailsLaterPushes) {
  BoundedQueue<int> q(1);
  ASSERT_TRUE(q.push(1));
  std::atomic<int> result{-1};
  std::thread producer([&] { result = q.push(2) ? 1 : 0; });
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(result.load(), -1) << "push() must wait on a full queue";
  q.close();
  producer.join();
  EXPECT_EQ(result.load(), 0);
  EXPECT_FALSE(q.try_push(3));
  bool accepted = true;
  EXPECT_FALSE(q.push_evicting(4, &accepted).has_value());
  EXPECT_FALSE(accepted);
  EXPECT_FALSE(q.wait_for_room());
  // What was queued before close() is still delivered, then the end.
  EXPECT_EQ(*q.pop(), 1);
  EXPECT_FALSE(q.pop().has_value());
}

TEST(BoundedQueue, DrainEmptiesAndFreesRoom) {
  BoundedQueue<int> q(3);
  q.push(1);
  q.push(2);
  const auto all = q.drain();
  EXPECT_EQ(all, (std::vector<int>{1, 2}));
  EXPECT_TRUE(q.empty());
  EXPECT_TRUE(q.wait_for_room());
}

}  // namespace
}  // namespace vti
