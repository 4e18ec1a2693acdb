// vti bench: the benchmark harness (sequences x configurations -> runs -> eval -> tables).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/vti/commands.hpp"
#include "eval/bench/bench.hpp"
#include "core/common/source_dir.hpp"

namespace fs = std::filesystem;

namespace vti::cli {

namespace {
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace

void add_bench_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("bench", "Run every (sequence, configuration) job, evaluate it and build the tables");
  struct Args {
    std::string profile = "quick", sequences = "all", configs = "all", baselines, out, seq_root, config_dir, seeds;
    int jobs = 0;
    double timeout = 0;
    bool force = false, list_jobs = false, no_tables = false, no_landscapes = false, no_runtime = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--profile", args->profile, "smoke | quick | full")->check(CLI::IsMember({"smoke", "quick", "full"}));
  cmd->add_option("--sequences", args->sequences, "all, or a comma list (DAY-OUT,NIGHT-OUT,...)");
  cmd->add_option("--configs", args->configs, "all (every config in configs/ that exists), none, or a comma list");
  cmd->add_option("--seeds", args->seeds,
                  "comma list of generator seeds (default 1): each sequence is generated and run per seed, the "
                  "tables give mean and spread");
  cmd->add_option("--baselines", args->baselines, "comma list of baseline systems (name or name:setup), or all");
  cmd->add_option("--jobs", args->jobs, "jobs run in parallel (default: number of cores)")->check(CLI::Range(1, 256));
  cmd->add_option("--out", args->out, "results root (default <repo>/results); runs go to <out>/<profile>/...");
  cmd->add_option("--seq-root", args->seq_root, "sequence cache root (default <repo>/sequences)");
  cmd->add_option("--config-dir", args->config_dir, "folder of <config>.json files (default <repo>/configs)");
  cmd->add_option("--timeout", args->timeout, "per-job timeout in seconds (default: by profile)")->check(CLI::PositiveNumber);
  cmd->add_flag("--force", args->force, "rerun jobs that already finished");
  cmd->add_flag("--list-jobs", args->list_jobs, "print one self-contained shell command per job and exit");
  cmd->add_flag("--no-tables", args->no_tables, "do not build tables (for distributed jobs)");
  cmd->add_flag("--no-landscapes", args->no_landscapes, "do not compute the residual landscapes");
  cmd->add_flag("--no-runtime", args->no_runtime, "no real-time runs for the runtime table");
  cmd->callback([action, args] {
    *action = [args]() -> int {
      bench::BenchOptions o;
      o.profile = args->profile;
      o.sequences = split_list(args->sequences);
      o.configs = split_list(args->configs);
      o.baselines = split_list(args->baselines);
      o.jobs = args->jobs > 0 ? args->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      o.results_root = args->out.empty() ? (fs::path(vti::source_dir()) / "results").string() : args->out;
      o.sequences_root = args->seq_root.empty() ? (fs::path(vti::source_dir()) / "sequences").string() : args->seq_root;
      o.configs_dir = args->config_dir.empty() ? (fs::path(vti::source_dir()) / "configs").string() : args->config_dir;
      o.force = args->force;
      o.job_timeout_s = args->timeout;
      o.tables = !args->no_tables;
      o.landscapes = !args->no_landscapes;
      o.runtime_runs = !args->no_runtime;
      for (const auto& s : split_list(args->seeds)) {
        size_t used = 0;
        unsigned long long v = 0;
        try {
          v = std::stoull(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || s[0] == '-') throw Error("expected a comma list of seeds, got '" + s + "'", {"", 0, "--seeds"});
        o.seeds.push_back(v);
      }
      Logger log(LogLevel::kInfo);
      if (args->list_jobs) {
        for (const auto& line : bench::list_job_commands(o, bench::plan_jobs(o))) std::cout << line << "\n";
        return 0;
      }
      const auto summary = bench::run_benchmark(o, log);
      return summary.harness_ok ? 0 : 1;
    };
  });
}

}  // namespace vti::cli
