#include "eval/bench/process.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

namespace vti::bench {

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
