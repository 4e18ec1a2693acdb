#include "core/common/thread_priority.hpp"

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace vti {

#ifdef __linux__
bool set_this_thread_nice(int nice) {
  // setpriority on a thread id changes that thread only (Linux threads are tasks).
  return setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice) == 0;
}

bool set_this_thread_idle_policy() {
  sched_param p{};
  p.sched_priority = 0;
  return pthread_setschedparam(pthread_self(), SCHED_IDLE, &p) == 0;
}

bool this_thread_has_idle_policy() {
  int policy = 0;
  sched_param p{};
  return pthread_getschedparam(pthread_self(), &policy, &p) == 0 && policy == SCHED_IDLE;
}
#else
bool set_this_thread_nice(int) { return false; }
bool set_this_thread_idle_policy() { return false; }
bool this_thread_has_idle_policy() { return false; }
#endif

}  // namespace vti
