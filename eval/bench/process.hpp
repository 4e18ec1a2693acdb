#pragma once
// Child processes for the benchmark: each job runs in its own process group so that a crash or
// a hang is contained, recorded and killed without touching the other jobs.
#include <sys/types.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vti::bench {

struct ProcessResult {
  bool started = false;
  bool timed_out = false;
  int exit_code = -1;   ///< valid when exited normally
  int signal = 0;       ///< terminating signal, 0 if none
  double wall_s = 0.0;
  bool ok() const { return started && !timed_out && signal == 0 && exit_code == 0; }
  /// "exit 0", "exit 3", "signal 11 (SIGSEGV)", "timeout after 120 s"
  std::string describe() const;
};

/// A started child. Poll it with `poll()`; `kill()` ends its whole process group.
class ChildProcess {
 public:
  /// Starts argv[0] (searched in PATH) with stdout+stderr appended to `log_path`.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s);
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  /// Non-blocking: true once the child has finished (exited, crashed, or was killed on timeout).
  bool poll();
  const ProcessResult& result() const { return result_; }

 private:
  void kill_group();
  pid_t pid_ = -1;
  double start_ms_ = 0.0;
  double timeout_s_ = 0.0;
  bool done_ = false;
  ProcessResult result_;
};

/// Runs `count` child processes, at most `width` at a time, in index order; blocks until all
/// have finished. `launch(i)` prepares and starts item i; `finished(i, result)` is called from
/// this thread as each one ends (in completion order); `idle(running)` while nothing ended.
struct ProcessPool {
  using Launch = std::function<std::unique_ptr<ChildProcess>(size_t)>;
  using Finished = std::function<void(size_t, const ProcessResult&)>;
  using Idle = std::function<void(size_t running)>;
  static void run(size_t count, int width, const Launch& launch, const Finished& finished, const Idle& idle = {});
};

/// Runs to completion (blocking), for single commands such as generation or tables.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s);

/// Quotes an argument for a POSIX shell.
std::string shell_quote(const std::string& arg);
std::string shell_join(const std::vector<std::string>& argv);

/// Absolute path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace vti::bench
