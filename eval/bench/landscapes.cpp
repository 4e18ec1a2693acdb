#include "eval/bench/landscapes.hpp"

#include "eval/bench/sequence_cache.hpp"

#include <filesystem>
#include <fstream>
#include <memory>

#include "eval/bench/process.hpp"
#include "eval/landscape_results.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

std::string landscapes_dir(const BenchOptions& o) {
  return fs::absolute(fs::path(o.results_root) / o.profile / "landscapes").string();
}

LandscapeRunSummary run_landscapes(const std::string& vti, const BenchOptions& o,
                                   const std::vector<SequenceRequest>& sequences, Logger& log) {
  LandscapeRunSummary summary;
  const fs::path root = landscapes_dir(o);
  fs::create_directories(root);
  // Marks the folder so that `vti tables` never reads it as a configuration.
  std::ofstream(root / eval::kLandscapesMarker) << "written by vti bench\n";
  const fs::path seq_root = fs::absolute(fs::path(o.sequences_root) / o.profile);
  std::vector<SequenceRequest> todo;
  for (const auto& s : sequences) {
    if (!o.force && output_current((root / s.folder() / "landscape.json").string(), (seq_root / s.folder()).string())) {
      ++summary.cached;
      continue;
    }
    todo.push_back(s);
  }
  if (summary.cached > 0) log.info("bench: {} landscape(s) already computed, skipped", summary.cached);
  auto launch = [&](size_t k) {
    const fs::path out = root / todo[k].folder();
    fs::remove_all(out);
    fs::create_directories(out);
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{vti, "landscape", "--sequence", (seq_root / todo[k].folder()).string(), "--out",
                                 out.string()},
        (out / "landscape.log").string());
  };
  auto done = [&](size_t k, const ProcessResult& r) {
    const fs::path out = root / todo[k].folder();
    summary.wall_s += r.wall_s;
    if (r.ok() && fs::exists(out / "landscape.json")) {
      ++summary.computed;
      log.info("bench: landscape {} in {:.1f} s", todo[k].folder(), r.wall_s);
    } else {
      ++summary.failed;
      log.error("bench: landscape {} failed ({}); see {}", todo[k].folder(), r.describe(),
                (out / "landscape.log").string());
    }
  };
  ProcessPool::run(todo.size(), o.jobs, launch, done);
  return summary;
}

}  // namespace vti::bench
