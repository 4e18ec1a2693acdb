#pragma once
// The whole benchmark: ensure sequences, run jobs, evaluate, build tables.
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "eval/bench/job_plan.hpp"
#include "eval/bench/runner.hpp"

namespace vti::bench {

struct BenchSummary {
  std::vector<JobOutcome> outcomes;
  bool harness_ok = true;     ///< false if generation or table building failed
  std::string tables_dir;     ///< <results>/<profile>/tables
  std::string main_table;     ///< path of the main Markdown table, if written
};

BenchSummary run_benchmark(const BenchOptions& options, Logger& log);

/// Evaluates one finished job against its sequence's LiDAR ground truth: writes eval.json with the
/// final status; TF/IF/crashed/timeout/n-a runs carry no numbers.
void evaluate_job(const Job& job);

}  // namespace vti::bench
