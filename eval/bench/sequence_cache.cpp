#include "eval/bench/sequence_cache.hpp"

#include <unistd.h>

#include <filesystem>
#include <memory>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/bench/process.hpp"
#include "sequences/generate.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

bool sequence_complete(const std::string& dir) {
  return fs::exists(fs::path(dir) / "sequence.json") && fs::exists(fs::path(dir) / "mav0" / "imu0" / "data.csv");
}

bool sequence_current(const std::string& dir) {
  if (!sequence_complete(dir)) return false;
  try {
    const auto info = config::read_json_file((fs::path(dir) / "sequence.json").string());
    return info.value("generator_version", std::string()) == sequences::kGeneratorVersion;
  } catch (const std::exception&) {
    return false;  // unreadable: generate it again
  }
}

bool output_current(const std::string& output, const std::string& sequence_dir) {
  std::error_code ec;
  const auto out_time = fs::last_write_time(output, ec);
  if (ec) return false;
  const auto seq_time = fs::last_write_time(fs::path(sequence_dir) / "sequence.json", ec);
  return ec || out_time >= seq_time;  // no sequence to compare with: the output stands
}

void ensure_sequences(const std::string& vti, const std::string& cache_root, const std::string& profile,
                      const std::vector<SequenceRequest>& requests, int jobs, Logger& log) {
  const fs::path root = fs::path(cache_root) / profile;
  std::vector<SequenceRequest> missing;
  for (const auto& r : requests) {
    const std::string dir = (root / r.folder()).string();
    if (sequence_current(dir)) continue;
    if (sequence_complete(dir))
      log.warn("bench: {} was written by another generator version; generating it again", dir);
    missing.push_back(r);
  }
  if (missing.empty()) return;
  fs::create_directories(root / ".logs");
  log.info("bench: generating {} missing or stale {} sequence(s) into {}", missing.size(), profile, root.string());
  auto tmp_dir = [&](size_t k) { return root / (".tmp-" + missing[k].folder() + "-" + std::to_string(::getpid())); };
  auto log_path = [&](size_t k) { return (root / ".logs" / (missing[k].folder() + ".log")).string(); };
  size_t finished = 0;
  auto launch = [&](size_t k) {
    fs::remove_all(tmp_dir(k));
    fs::create_directories(tmp_dir(k));
    fs::remove(log_path(k));
    // Generation has no timeout of its own: its speed is benchmarked separately.
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{vti, "generate", "--sequence", missing[k].name, "--profile", profile, "--seed",
                                 std::to_string(missing[k].seed), "--out", tmp_dir(k).string()},
        log_path(k));
  };
  auto done = [&](size_t k, const ProcessResult& r) {
    const fs::path produced = tmp_dir(k) / missing[k].name;
    const std::string folder = missing[k].folder();
    if (!r.ok() || !sequence_complete(produced.string())) {
      fs::remove_all(tmp_dir(k));
      throw Error("generating " + folder + " failed (" + r.describe() + "); see its log", {log_path(k)});
    }
    fs::remove_all(root / folder);
    fs::rename(produced, root / folder);
    fs::remove_all(tmp_dir(k));
    ++finished;
    log.info("bench: generated {} ({}/{}) in {:.1f} s", folder, finished, missing.size(), r.wall_s);
  };
  ProcessPool::run(missing.size(), jobs, launch, done);
}

}  // namespace vti::bench
