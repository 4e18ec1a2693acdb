#pragma once
// Lowering the calling thread's CPU priority (Linux; elsewhere these do nothing and return false).
// Real-time mode runs throughput work (window solves, image decoding) beside the latency-bound
// tracking thread on a 2-core budget. Failing to lower a priority costs latency, never correctness,
// so callers may ignore the result; threads started afterwards inherit the setting.

namespace vti {

/// Sets this thread's nice value (0..19). Returns whether the kernel accepted it.
bool set_this_thread_nice(int nice);

/// Moves this thread to SCHED_IDLE: it runs on whatever time normal threads leave, and a normal
/// thread that wakes up preempts it at once instead of waiting for the scheduler's slice or tick.
/// Returns whether the kernel accepted it.
bool set_this_thread_idle_policy();

/// Whether this thread runs under SCHED_IDLE.
bool this_thread_has_idle_policy();

}  // namespace vti
