#pragma once
// Runs benchmark jobs: up to N child processes at a time, each with a timeout; records crashes
// and hangs in the job's status.json; evaluates each finished run; resumes finished jobs.
#include <functional>
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "core/common/run_status.hpp"
#include "eval/bench/job_plan.hpp"

namespace vti::bench {

struct JobOutcome {
  Job job;
  RunStatus status = RunStatus::kNotAvailable;  ///< final status written to status.json
  bool skipped = false; ///< finished earlier, not rerun (resume)
  double wall_s = 0.0;
  std::string message;
};

struct RunnerOptions {
  int jobs = 1;
  double timeout_s = 180;
  bool force = false;
  bool quiet = false;
};

/// Called after each job's process ends and its status is final: writes <run_dir>/eval.json.
using EvaluateFn = std::function<void(const Job& job)>;

/// True when the job's run folder holds a readable eval.json with a status.
bool job_finished(const Job& job);

/// Runs all jobs and returns one outcome per job, in the input order.
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options,
                                 const EvaluateFn& evaluate, Logger& log);

/// Writes the final status after the process: keeps what the job wrote unless it crashed or
/// hung, in which case status.json says so (with the exit code / signal and the log's tail).
RunStatus finalize_status(const Job& job, bool timed_out, bool crashed, const std::string& how);

}  // namespace vti::bench
