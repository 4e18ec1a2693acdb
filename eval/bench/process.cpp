#include "eval/bench/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/common/error.hpp"
#include "core/common/latency_stats.hpp"

namespace vti::bench {

std::string ProcessResult::describe() const {
  if (!started) return "could not start";
  if (timed_out) return "timeout after " + std::to_string(static_cast<int>(wall_s)) + " s";
  if (signal != 0) return "signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit " + std::to_string(exit_code);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s)
    : timeout_s_(timeout_s) {
  require(!argv.empty(), "empty command");
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  require(fd >= 0, std::string("cannot open log file: ") + std::strerror(errno), {log_path});
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  start_ms_ = now_ms();
  pid_ = ::fork();
  if (pid_ == 0) {
    // Child: own process group, so a timeout kills everything it spawned too.
    ::setpgid(0, 0);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execvp(cargv[0], cargv.data());
    std::fprintf(stderr, "exec %s failed: %s\n", cargv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(fd);
  require(pid_ > 0, std::string("fork failed: ") + std::strerror(errno));
  ::setpgid(pid_, pid_);  // also from the parent, to win the race with exec
  result_.started = true;
}

ChildProcess::~ChildProcess() {
  if (!done_ && pid_ > 0) {
    kill_group();
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
}

void ChildProcess::kill_group() {
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
}

bool ChildProcess::poll() {
  if (done_) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  result_.wall_s = (now_ms() - start_ms_) / 1000.0;
  if (r == pid_) {
    done_ = true;
    if (WIFEXITED(status)) result_.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) result_.signal = WTERMSIG(status);
    ::kill(-pid_, SIGKILL);  // reap any grandchildren left behind
    return true;
  }
  if (timeout_s_ > 0 && result_.wall_s > timeout_s_) {
    kill_group();
    ::waitpid(pid_, &status, 0);
    result_.timed_out = true;
    done_ = true;
    return true;
  }
  return false;
}

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path, double timeout_s) {
  ChildProcess child(argv, log_path, timeout_s);
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return child.result();
}

void ProcessPool::run(size_t count, int width, const Launch& launch, const Finished& finished, const Idle& idle) {
  struct Active {
    size_t index;
    std::unique_ptr<ChildProcess> child;
  };
  std::vector<Active> active;
  size_t next = 0;
  while (next < count || !active.empty()) {
    while (next < count && static_cast<int>(active.size()) < std::max(1, width)) {
      active.push_back({next, launch(next)});
      ++next;
    }
    bool progressed = false;
    for (size_t k = 0; k < active.size();) {
      if (!active[k].child->poll()) {
        ++k;
        continue;
      }
      Active a = std::move(active[k]);
      active.erase(active.begin() + static_cast<long>(k));
      finished(a.index, a.child->result());
      progressed = true;
    }
    if (!progressed) {
      if (idle) idle(active.size());
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
}

std::string shell_quote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=,:+@") ==
                          std::string::npos)
    return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string shell_join(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) out += (out.empty() ? "" : " ") + shell_quote(a);
  return out;
}

std::string self_executable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

}  // namespace vti::bench
