#include <gtest/gtest.h>

#include <thread>

#include "core/common/thread_priority.hpp"

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace vti {
namespace {

#ifdef __linux__
int this_thread_nice() { return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))); }

// Each setting applies to the calling thread only (the window thread, not the tracking thread),
// and threads started from it inherit it (the solver's worker threads).
TEST(ThreadPriority, NiceAppliesToTheCallingThreadAndIsInherited) {
  const int main_nice = this_thread_nice();
  int set_nice = -100, child_nice = -100;
  std::thread t([&] {
    ASSERT_TRUE(set_this_thread_nice(main_nice + 3));
    set_nice = this_thread_nice();
    std::thread c([&] { child_nice = this_thread_nice(); });
    c.join();
  });
  t.join();
  EXPECT_EQ(set_nice, main_nice + 3);
  EXPECT_EQ(child_nice, main_nice + 3);
  EXPECT_EQ(this_thread_nice(), main_nice);
}

TEST(ThreadPriority, IdlePolicyAppliesToTheCallingThreadAndIsInherited) {
  bool set = false, child = false;
  std::thread t([&] {
    ASSERT_TRUE(set_this_thread_idle_policy());
    set = this_thread_has_idle_policy();
    std::thread c([&] { child = this_thread_has_idle_policy(); });
    c.join();
  });
  t.join();
  EXPECT_TRUE(set);
  EXPECT_TRUE(child);
  EXPECT_FALSE(this_thread_has_idle_policy());
}

TEST(ThreadPriority, FifoAppliesToTheCallingThreadOnlyAndIsNotInherited) {
  bool accepted = false, set = false, child = true;
  std::thread t([&] {
    accepted = set_this_thread_fifo(1);
    set = this_thread_has_fifo_policy();
    std::thread c([&] { child = this_thread_has_fifo_policy(); });
    c.join();
  });
  t.join();
  // Without the privilege (an unprivileged CI runner) the call must say so and change nothing.
  EXPECT_EQ(set, accepted);
  EXPECT_FALSE(child);  // reset on fork: started threads run normally
  EXPECT_FALSE(this_thread_has_fifo_policy());
  EXPECT_FALSE(set_this_thread_fifo(0));  // not a SCHED_FIFO priority
}

TEST(ThreadPriority, ScopedFifoRestoresTheNormalPolicy) {
  bool inside = false, after = true, active = false;
  std::thread t([&] {
    {
      ScopedFifoPriority fifo(2);
      active = fifo.active();
      inside = this_thread_has_fifo_policy();
    }
    after = this_thread_has_fifo_policy();
  });
  t.join();
  EXPECT_EQ(inside, active);
  EXPECT_FALSE(after);
}
#endif

}  // namespace
}  // namespace vti
