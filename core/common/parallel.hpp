#pragma once
// Fork-join over a fixed number of parts: part 0 on the calling thread, the others on their own
// threads, all joined before returning. Callers split their work by the part count they are
// given (never by the machine's core count) and combine the parts' results in part order, so
// the outcome does not depend on scheduling. Threads inherit the caller's priority (nice).
#include <thread>
#include <vector>

namespace vti {

template <class Fn>
void run_parts(int parts, Fn&& fn) {
  std::vector<std::thread> workers;
  for (int k = 1; k < parts; ++k) workers.emplace_back([&fn, k] { fn(k); });
  if (parts > 0) fn(0);
  for (auto& w : workers) w.join();
}

/// [begin, end) of part k when n items are split into `parts` contiguous ranges.
inline std::pair<size_t, size_t> part_range(size_t n, int parts, int k) {
  return {n * static_cast<size_t>(k) / static_cast<size_t>(parts), n * static_cast<size_t>(k + 1) / static_cast<size_t>(parts)};
}

}  // namespace vti
