#pragma once
// Running the benchmark's jobs: a pool of child processes (core/common/child_process.hpp, the
// runner the baseline adapters use too), and shell quoting for the job listing.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/child_process.hpp"

namespace vti::bench {

/// Runs `count` child processes, at most `width` at a time, in index order; blocks until all
/// have finished. `launch(i)` prepares and starts item i; `finished(i, result)` is called from
/// this thread as each one ends (in completion order); `idle(running)` while nothing ended.
struct ProcessPool {
  using Launch = std::function<std::unique_ptr<ChildProcess>(size_t)>;
  using Finished = std::function<void(size_t, const ProcessResult&)>;
  using Idle = std::function<void(size_t running)>;
  static void run(size_t count, int width, const Launch& launch, const Finished& finished, const Idle& idle = {});
};

/// Quotes an argument for a POSIX shell.
std::string shell_quote(const std::string& arg);
std::string shell_join(const std::vector<std::string>& argv);

/// Absolute path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace vti::bench
