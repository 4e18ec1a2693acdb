#pragma once
// Runs an external program in its own process group with a wall-clock limit, its stdout and
// stderr appended to a log file. POSIX only (fork/exec); no shell is involved.
#include <string>
#include <vector>

namespace vti::baselines {

struct ProcessResult {
  bool started = false;     ///< false: exec failed (see error)
  std::string error;        ///< why it did not start
  bool timed_out = false;   ///< killed after the limit
  int exit_code = -1;       ///< valid when it exited normally
  int signal = 0;           ///< terminating signal, 0 if it exited
  double wall_s = 0.0;
  double peak_rss_mb = 0.0; ///< maximum resident set size of the child (getrusage via wait4)
};

/// Starts argv[0] (searched in PATH when it has no '/') in `cwd`. On timeout the whole process
/// group gets SIGTERM, then SIGKILL after `grace_s`.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd, const std::string& log_path,
                          double timeout_s, double grace_s = 2.0);

}  // namespace vti::baselines
