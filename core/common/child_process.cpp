#include "core/common/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"

namespace vti {

std::string ProcessResult::describe() const {
  if (!started) return "could not start: " + error;
  if (timed_out) return "timeout after " + std::to_string(static_cast<int>(wall_s)) + " s";
  if (signal != 0) return "signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit " + std::to_string(exit_code);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path,
                           const ProcessOptions& options)
    : options_(options) {
  require(!argv.empty() && !argv[0].empty(), "empty command line");
  // Everything the child touches is prepared before fork: after it only async-signal-safe calls.
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  require(log_fd >= 0, std::string("cannot open log file: ") + std::strerror(errno), {log_path});
  int err_pipe[2];
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(log_fd);
    throw Error(std::string("pipe failed: ") + std::strerror(errno));
  }
  const char* cwd = options_.cwd.empty() ? nullptr : options_.cwd.c_str();
  start_ms_ = now_ms();
  const pid_t parent = ::getpid();  // before fork: the child compares it with getppid()
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(log_fd);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    throw Error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    int code = 0;
    if (cwd && ::chdir(cwd) != 0) {
      code = errno;
    } else {
      ::execvp(args[0], args.data());
      code = errno;
    }
    ssize_t w = ::write(err_pipe[1], &code, sizeof(code));
    (void)w;
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);  // also from the parent, so the group exists before any kill
  ::close(log_fd);
  ::close(err_pipe[1]);
  int child_errno = 0;
  const ssize_t n = ::read(err_pipe[0], &child_errno, sizeof(child_errno));  // EOF at exec
  ::close(err_pipe[0]);
  result_.started = (n == 0);
  if (!result_.started)
    result_.error = std::string(std::strerror(child_errno)) + ": " + (cwd ? "cd " + options_.cwd + ", " : "") + argv[0];
}

ChildProcess::~ChildProcess() {
  if (!done_ && pid_ > 0) {
    ::kill(-pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

void ChildProcess::reap(int status) {
  done_ = true;
  if (WIFEXITED(status)) result_.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
  ::kill(-pid_, SIGKILL);  // whatever it left behind in its group goes with it
}

bool ChildProcess::poll() {
  if (done_) return true;
  int status = 0;
  struct rusage usage {};
  const pid_t r = ::wait4(pid_, &status, WNOHANG, &usage);
  result_.wall_s = (now_ms() - start_ms_) / 1000.0;
  if (r == pid_) {
    result_.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
    reap(status);
    return true;
  }
  const bool over = options_.timeout_s > 0 && result_.wall_s > options_.timeout_s;
  if (over && !term_sent_ && options_.grace_s > 0) {
    result_.timed_out = true;
    ::kill(-pid_, SIGTERM);
    term_sent_ = true;
    term_at_s_ = result_.wall_s;
  } else if (over && (!term_sent_ || result_.wall_s > term_at_s_ + options_.grace_s)) {
    result_.timed_out = true;
    ::kill(-pid_, SIGKILL);
    ::wait4(pid_, &status, 0, &usage);
    result_.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
    reap(status);
    return true;
  }
  return false;
}

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path,
                          const ProcessOptions& options) {
  ChildProcess child(argv, log_path, options);
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return child.result();
}

}  // namespace vti
