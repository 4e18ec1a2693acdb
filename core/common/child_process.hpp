#pragma once
// Child processes for the harness and the baseline adapters: argv (no shell), stdout and stderr
// appended to a log file, its own process group so a crash or a hang is contained and killed
// with everything it spawned, and a wall-clock limit. POSIX only (fork/exec).
#include <sys/types.h>

#include <string>
#include <vector>

namespace vti {

struct ProcessResult {
  bool started = false;     ///< false: exec (or chdir) failed, see `error`
  std::string error;        ///< why it did not start
  bool timed_out = false;   ///< killed after the limit
  int exit_code = -1;       ///< valid when it exited normally
  int signal = 0;           ///< terminating signal, 0 if it exited
  double wall_s = 0.0;
  double peak_rss_mb = 0.0; ///< the child's maximum resident set size (wait4's rusage)
  bool ok() const { return started && !timed_out && signal == 0 && exit_code == 0; }
  /// "exit 0", "exit 3", "signal 11 (Segmentation fault)", "timeout after 120 s", "could not start: ..."
  std::string describe() const;
};

struct ProcessOptions {
  std::string cwd;        ///< working folder of the child; "" = the caller's
  double timeout_s = 0;   ///< <= 0: no limit
  double grace_s = 0;     ///< on timeout: SIGTERM, then SIGKILL after this long (0: SIGKILL at once)
};

/// A started child, polled without blocking. The child dies with its parent (PR_SET_PDEATHSIG),
/// so killing the harness never leaves orphaned jobs behind.
class ChildProcess {
 public:
  /// Starts argv[0] (searched in PATH when it has no '/') with stdout+stderr appended to `log_path`.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path, const ProcessOptions& options = {});
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  /// True once the child has finished (exited, crashed, failed to start or was killed on timeout).
  bool poll();
  const ProcessResult& result() const { return result_; }

 private:
  void reap(int status);
  pid_t pid_ = -1;
  double start_ms_ = 0.0;
  ProcessOptions options_;
  bool done_ = false;
  bool term_sent_ = false;
  double term_at_s_ = 0.0;
  ProcessResult result_;
};

/// Runs to completion (blocking).
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path,
                          const ProcessOptions& options = {});

}  // namespace vti
