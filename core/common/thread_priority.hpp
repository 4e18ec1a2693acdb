#pragma once
// The calling thread's CPU priority (Linux; elsewhere these do nothing and return false).
// Real-time mode runs throughput work (window solves, image decoding) beside the latency-bound
// tracking thread on a 2-core budget. Failing to change a priority costs latency, never
// correctness, so callers may ignore the result; threads started afterwards inherit nice and
// SCHED_IDLE, but not the SCHED_FIFO of set_this_thread_fifo.

namespace vti {

/// Sets this thread's nice value (0..19). Returns whether the kernel accepted it.
bool set_this_thread_nice(int nice);

/// Moves this thread to SCHED_IDLE: it runs on whatever time normal threads leave, and a normal
/// thread that wakes up preempts it at once instead of waiting for the scheduler's slice or tick.
/// Returns whether the kernel accepted it.
bool set_this_thread_idle_policy();

/// Whether this thread runs under SCHED_IDLE.
bool this_thread_has_idle_policy();

/// Moves this thread to SCHED_FIFO at `priority` (1..99): when it wakes it preempts every normal
/// thread at once. Threads it starts later get normal scheduling (SCHED_RESET_ON_FORK), so work
/// it hands off does not inherit the privilege. Needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at
/// least `priority`; returns whether the kernel accepted it. The kernel's real-time throttling
/// (sched_rt_runtime_us) still leaves the other threads time should this one spin.
bool set_this_thread_fifo(int priority);

/// Whether this thread runs under SCHED_FIFO.
bool this_thread_has_fifo_policy();

/// set_this_thread_fifo for a scope: the thread's previous policy and priority come back when
/// it ends (a worker thread that runs several jobs must not keep the privilege).
class ScopedFifoPriority {
 public:
  explicit ScopedFifoPriority(int priority);
  ~ScopedFifoPriority();
  ScopedFifoPriority(const ScopedFifoPriority&) = delete;
  ScopedFifoPriority& operator=(const ScopedFifoPriority&) = delete;
  bool active() const { return active_; }

 private:
  bool active_ = false;
  int old_policy_ = 0, old_priority_ = 0;
};

}  // namespace vti
