#include "eval/bench/sequence_cache.hpp"

#include <unistd.h>

#include <filesystem>
#include <memory>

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
  auto tmp_dir = [&](size_t k) { return root / (".tmp-" + missing[k] + "-" + std::to_string(::getpid())); };
  auto log_path = [&](size_t k) { return (root / ".logs" / (missing[k] + ".log")).string(); };
  size_t finished = 0;
  auto launch = [&](size_t k) {
    fs::remove_all(tmp_dir(k));
    fs::create_directories(tmp_dir(k));
    fs::remove(log_path(k));
    // Generation has no timeout of its own: its speed is benchmarked separately.
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{vti, "generate", "--sequence", missing[k], "--profile", profile, "--out",
                                 tmp_dir(k).string()},
        log_path(k));
  };
  auto done = [&](size_t k, const ProcessResult& r) {
    const fs::path produced = tmp_dir(k) / missing[k];
    if (!r.ok() || !sequence_complete(produced.string())) {
      fs::remove_all(tmp_dir(k));
      throw Error("generating " + missing[k] + " failed (" + r.describe() + "); see its log", {log_path(k)});
    }
    fs::remove_all(root / missing[k]);
    fs::rename(produced, root / missing[k]);
    fs::remove_all(tmp_dir(k));
    ++finished;
    log.info("bench: generated {} ({}/{}) in {:.1f} s", missing[k], finished, missing.size(), r.wall_s);
  };
  ProcessPool::run(missing.size(), jobs, launch, done);
}

}  // namespace vti::bench
