#include "eval/bench/bench.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "eval/bench/landscapes.hpp"
#include "eval/bench/maps.hpp"
#include "eval/bench/process.hpp"
#include "eval/results.hpp"
#include "eval/bench/sequence_cache.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

BenchSummary run_benchmark(const BenchOptions& o, Logger& log) {
  BenchSummary summary;
  const std::vector<Job> jobs = plan_jobs(o);
  const std::string vti = o.vti_binary.empty() ? self_executable() : o.vti_binary;
  if (jobs.empty()) {
    log.warn("bench: no jobs (no configs or baselines selected)");
  }
  // Only sequences that some unfinished job or missing landscape needs are generated.
  std::vector<SequenceRequest> needed, benchmarked;
  auto add = [](std::vector<SequenceRequest>& v, const SequenceRequest& r) {
    if (std::find(v.begin(), v.end(), r) == v.end()) v.push_back(r);
  };
  for (const auto& j : jobs) {
    add(benchmarked, j.request());
    // A stale sequence (another generator version) is generated again, and its runs with it.
    const bool stale = sequence_complete(j.sequence_dir) && !sequence_current(j.sequence_dir);
    if (o.force || stale || !job_finished(j)) add(needed, j.request());
  }
  const std::vector<Job> runtime_jobs = plan_runtime_jobs(o);
  for (const auto& j : runtime_jobs)
    if (o.force || !job_finished(j)) add(needed, j.request());
  if (o.landscapes)
    for (const auto& r : benchmarked)
      if (o.force || !output_current((fs::path(landscapes_dir(o)) / r.folder() / "landscape.json").string(),
                                     (fs::path(o.sequences_root) / o.profile / r.folder()).string()))
        add(needed, r);
  ensure_sequences(vti, o.sequences_root, o.profile, needed, o.jobs, log);

  RunnerOptions ro;
  ro.jobs = o.jobs;
  ro.force = o.force;
  ro.timeout_s = o.job_timeout_s > 0 ? o.job_timeout_s : default_job_timeout_s(o.profile);
  summary.outcomes = run_jobs(jobs, ro, evaluate_job, log);

  std::map<std::string, int> counts;
  for (const auto& out : summary.outcomes) ++counts[to_string(out.status)];
  std::string line;
  for (const auto& [status, n] : counts) line += fmt::format("{}{}: {}", line.empty() ? "" : ", ", status, n);
  log.info("bench: job statuses: {}", line.empty() ? "none" : line);

  if (!runtime_jobs.empty()) {
    // One at a time, after the others: real-time figures need the machine to themselves.
    const fs::path dir = fs::path(o.results_root) / o.profile / kRuntimeFolder;
    fs::create_directories(dir);
    std::ofstream(dir / eval::kRuntimeMarker) << "written by vti bench\n";
    RunnerOptions rt = ro;
    rt.jobs = 1;
    const auto outcomes = run_jobs(runtime_jobs, rt, evaluate_job, log);
    log.info("bench: {} real-time run(s) for the runtime table in {}", outcomes.size(), dir.string());
  }

  if (o.landscapes && !benchmarked.empty()) {
    const LandscapeRunSummary ls = run_landscapes(vti, o, benchmarked, log);
    log.info("bench: landscapes: {} computed ({:.1f} s of child time), {} cached, {} failed", ls.computed, ls.wall_s,
             ls.cached, ls.failed);
  }

  if (!o.tables) return summary;
  const fs::path results = fs::absolute(fs::path(o.results_root) / o.profile);
  render_maps(vti, jobs, results.string(), log);
  summary.tables_dir = (results / "tables").string();
  fs::create_directories(summary.tables_dir);
  const std::string tables_log = (results / "tables.log").string();
  fs::remove(tables_log);
  const auto r = run_process({vti, "tables", "--results", results.string(), "--out", summary.tables_dir}, tables_log,
                             ProcessOptions{"", 600, 0});
  std::ifstream tl(tables_log);
  std::cerr << tl.rdbuf();
  if (!r.ok()) {
    log.error("bench: building tables failed ({}); see {}", r.describe(), tables_log);
    summary.harness_ok = false;
    return summary;
  }
  const fs::path main_table = fs::path(summary.tables_dir) / "results.md";
  if (fs::exists(main_table)) {
    summary.main_table = main_table.string();
    std::ifstream in(main_table);
    std::cout << in.rdbuf() << std::flush;
  }
  const fs::path claims = fs::path(summary.tables_dir) / "claims_summary.md";
  if (fs::exists(claims)) {
    std::ifstream in(claims);
    std::cout << "\n" << in.rdbuf() << std::flush;
  }
  log.info("bench: tables written to {}", summary.tables_dir);
  return summary;
}

}  // namespace vti::bench
