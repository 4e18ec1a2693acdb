#pragma once
// The benchmark matrix: which (sequence, configuration) jobs exist and the command each runs.
#include <cstdint>
#include <string>
#include <vector>

namespace vti::bench {

/// The five sequences of the paper, in table order.
const std::vector<std::string>& all_sequences();
/// Estimator configurations in table order; "all" means those whose configs/<name>.json exists.
const std::vector<std::string>& known_configs();
/// Profile names and their default per-job timeout in seconds.
double default_job_timeout_s(const std::string& profile);
void validate_profile(const std::string& profile);

struct BenchOptions {
  std::string profile = "quick";        ///< smoke | quick | full
  std::vector<std::string> sequences;   ///< empty: all five
  std::vector<uint64_t> seeds;          ///< generator seeds; empty: the default seed only
  std::vector<std::string> configs;     ///< empty: every known config that exists; {"none"}: none
  std::vector<std::string> baselines;   ///< "name" (all its setups) or "name:setup"; empty: none
  int jobs = 1;                         ///< concurrent jobs
  std::string results_root = "results"; ///< runs go to <results_root>/<profile>/<config>/<sequence>
  std::string sequences_root = "sequences";  ///< cache: <sequences_root>/<profile>/<NAME>
  std::string configs_dir;              ///< where <config>.json live
  bool force = false;                   ///< rerun finished jobs
  double job_timeout_s = 0;             ///< 0: the profile's default
  std::string vti_binary;               ///< the program the jobs run; default: this executable
  std::string run_mode = "blocking";    ///< estimator mode for benchmark runs (deterministic)
  bool tables = true;                   ///< build tables when the jobs are done
  bool landscapes = true;               ///< residual landscape per sequence and seed (cached)
  bool runtime_runs = true;             ///< one real-time run per estimator config for the runtime table
};

/// One generated sequence: the name and the seed it is generated with.
struct SequenceRequest {
  std::string name;
  uint64_t seed = 1;
  std::string folder() const;  ///< "DAY-OUT", "DAY-OUT.seed2" (eval/seeds.hpp)
  bool operator==(const SequenceRequest& o) const { return name == o.name && seed == o.seed; }
};

/// The seeds to run: `options.seeds`, or the default seed alone.
std::vector<uint64_t> bench_seeds(const BenchOptions& options);

struct Job {
  std::string kind;          ///< "estimator" or "baseline"
  std::string config;        ///< column name: config name, or "<baseline>-<setup>"
  std::string sequence;      ///< "DAY-OUT" (without the seed)
  uint64_t seed = 1;
  std::string sequence_dir;
  std::string run_dir;
  std::vector<std::string> argv;  ///< the job's command
  SequenceRequest request() const { return {sequence, seed}; }
  std::string id() const { return config + "/" + request().folder(); }
};

/// Expands the options into jobs (resolving "all", checking names). Errors name the unknown item.
std::vector<Job> plan_jobs(const BenchOptions& options);

/// Folder of the real-time runs under results/<profile>/ (marked so it is not a configuration).
constexpr const char* kRuntimeFolder = "runtime";

/// The runtime table's jobs (Table VI is measured on DAY-OUT): each estimator configuration once
/// in real-time mode on DAY-OUT (or the first selected sequence), default seed, into
/// <results>/<profile>/runtime/<config>/<SEQ>.
std::vector<Job> plan_runtime_jobs(const BenchOptions& options);

/// Baseline (name, setup) pairs from configs/baselines.json for the given selectors.
std::vector<std::pair<std::string, std::string>> resolve_baselines(const std::vector<std::string>& selectors,
                                                                   const std::string& configs_dir);

/// One self-contained shell command per job: running it on any machine with the repo built
/// produces that job's run folder (eval.json included); `vti tables` then merges the results.
std::vector<std::string> list_job_commands(const BenchOptions& options, const std::vector<Job>& jobs);

}  // namespace vti::bench
