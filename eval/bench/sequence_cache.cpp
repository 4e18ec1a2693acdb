#include "eval/bench/sequence_cache.hpp"

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <thread>

#include "core/common/error.hpp"
#include "eval/bench/process.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

bool sequence_complete(const std::string& dir) {
  return fs::exists(fs::path(dir) / "sequence.json") && fs::exists(fs::path(dir) / "mav0" / "imu0" / "data.csv");
}

void ensure_sequences(const std::string& vti, const std::string& cache_root, const std::string& profile,
                      const std::vector<std::string>& names, int jobs, Logger& log) {
  const fs::path root = fs::path(cache_root) / profile;
  std::vector<std::string> missing;
  for (const auto& n : names)
    if (!sequence_complete((root / n).string())) missing.push_back(n);
  if (missing.empty()) return;
  fs::create_directories(root / ".logs");
  log.info("bench: generating {} missing {} sequence(s) into {}", missing.size(), profile, root.string());
  struct Gen {
    std::string name;
    fs::path tmp;
    std::string log_path;
    std::unique_ptr<ChildProcess> child;
  };
  std::vector<Gen> active;
  size_t next = 0, finished = 0;
  while (next < missing.size() || !active.empty()) {
    while (next < missing.size() && static_cast<int>(active.size()) < std::max(1, jobs)) {
      Gen g;
      g.name = missing[next++];
      g.tmp = root / (".tmp-" + g.name + "-" + std::to_string(::getpid()));
      fs::remove_all(g.tmp);
      fs::create_directories(g.tmp);
      g.log_path = (root / ".logs" / (g.name + ".log")).string();
      fs::remove(g.log_path);
      // Generation has no timeout of its own: its speed is benchmarked separately.
      g.child = std::make_unique<ChildProcess>(
          std::vector<std::string>{vti, "generate", "--sequence", g.name, "--profile", profile, "--out", g.tmp.string()},
          g.log_path, 0.0);
      active.push_back(std::move(g));
    }
    bool progressed = false;
    for (size_t k = 0; k < active.size();) {
      if (!active[k].child->poll()) {
        ++k;
        continue;
      }
      Gen g = std::move(active[k]);
      active.erase(active.begin() + static_cast<long>(k));
      const auto r = g.child->result();
      const fs::path produced = g.tmp / g.name;
      if (!r.ok() || !sequence_complete(produced.string())) {
        fs::remove_all(g.tmp);
        throw Error("generating " + g.name + " failed (" + r.describe() + "); see its log", {g.log_path});
      }
      fs::remove_all(root / g.name);
      fs::rename(produced, root / g.name);
      fs::remove_all(g.tmp);
      ++finished;
      log.info("bench: generated {} ({}/{}) in {:.1f} s", g.name, finished, missing.size(), r.wall_s);
      progressed = true;
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace vti::bench
