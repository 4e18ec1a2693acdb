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

bool set_this_thread_fifo(int priority) {
  sched_param p{};
  p.sched_priority = priority;
  // sched_setscheduler with pid 0 acts on the calling thread; pthread_setschedparam cannot set
  // the reset-on-fork flag.
  return sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &p) == 0;
}

bool this_thread_has_fifo_policy() { return (sched_getscheduler(0) & ~SCHED_RESET_ON_FORK) == SCHED_FIFO; }

ScopedFifoPriority::ScopedFifoPriority(int priority) {
  sched_param p{};
  old_policy_ = sched_getscheduler(0);
  if (old_policy_ < 0 || sched_getparam(0, &p) != 0) return;
  old_priority_ = p.sched_priority;
  active_ = set_this_thread_fifo(priority);
}

ScopedFifoPriority::~ScopedFifoPriority() {
  if (!active_) return;
  sched_param p{};
  p.sched_priority = old_priority_;
  sched_setscheduler(0, old_policy_, &p);  // dropping a real-time policy needs no privilege
}
#else
ScopedFifoPriority::ScopedFifoPriority(int) {}
ScopedFifoPriority::~ScopedFifoPriority() = default;
bool set_this_thread_fifo(int) { return false; }
bool this_thread_has_fifo_policy() { return false; }
bool set_this_thread_nice(int) { return false; }
bool set_this_thread_idle_policy() { return false; }
bool this_thread_has_idle_policy() { return false; }
#endif

}  // namespace vti
