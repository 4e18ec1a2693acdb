#include "baselines_adapters/common/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "core/common/error.hpp"

namespace vti::baselines {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& cwd, const std::string& log_path,
                          double timeout_s, double grace_s) {
  require(!argv.empty() && !argv[0].empty(), "empty command line");
  ProcessResult result;
  // Everything the child touches is prepared before fork: after fork only async-signal-safe
  // calls are allowed (the harness may run several jobs from threads).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  require(log_fd >= 0, std::string("cannot open log: ") + std::strerror(errno), {log_path});
  int err_pipe[2];
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(log_fd);
    throw Error(std::string("pipe failed: ") + std::strerror(errno));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t parent = ::getpid();  // before fork: the child compares it with getppid()
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    throw Error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    // Own process group (so a timeout kills the system's whole tree), but not an orphan: if
    // `vti baseline` itself is killed (e.g. by the bench's job timeout), the system goes too.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    int code = 0;
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) {
      code = errno;
    } else {
      ::execvp(args[0], args.data());
      code = errno;
    }
    ssize_t w = ::write(err_pipe[1], &code, sizeof(code));
    (void)w;
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so the group exists before any kill
  ::close(log_fd);
  ::close(err_pipe[1]);
  int child_errno = 0;
  const ssize_t n = ::read(err_pipe[0], &child_errno, sizeof(child_errno));
  ::close(err_pipe[0]);
  result.started = (n == 0);  // exec closed the pipe without writing
  if (!result.started) result.error = std::string(std::strerror(child_errno)) + ": " + argv[0];

  int status = 0;
  struct rusage usage {};
  bool done = false, term_sent = false;
  double term_at = 0.0;
  while (!done) {
    const pid_t r = ::wait4(pid, &status, WNOHANG, &usage);
    if (r == pid) {
      done = true;
      break;
    }
    if (r < 0 && errno != EINTR) break;
    const double t = seconds_since(t0);
    if (!term_sent && t > timeout_s) {
      result.timed_out = true;
      ::kill(-pid, SIGTERM);
      term_sent = true;
      term_at = t;
    } else if (term_sent && t > term_at + grace_s) {
      ::kill(-pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      done = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Whatever the child left behind in its group goes with it.
  ::kill(-pid, SIGKILL);
  result.wall_s = seconds_since(t0);
  result.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

}  // namespace vti::baselines
