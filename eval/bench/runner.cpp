#include "eval/bench/runner.hpp"

#include "eval/bench/sequence_cache.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "core/common/latency_stats.hpp"
#include "core/config/config.hpp"
#include "eval/bench/process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace vti::bench {

namespace {

std::string fmt_duration(double s) {
  const int t = static_cast<int>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof(buf), "%dh%02dm", t / 3600, (t / 60) % 60);
  else
    std::snprintf(buf, sizeof(buf), "%dm%02ds", t / 60, t % 60);
  return buf;
}

std::string log_tail(const std::string& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<size_t>(in.tellg());
  const size_t start = size > max_bytes ? size - max_bytes : 0;
  in.seekg(static_cast<std::streamoff>(start));
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s;
}

json read_json_or_null(const std::string& path) {
  if (!fs::exists(path)) return nullptr;
  try {
    return config::read_json_file(path);
  } catch (const Error&) {
    return nullptr;
  }
}

/// The status word of a status.json / eval.json object, when it holds a known one.
std::optional<RunStatus> status_of(const json& j) {
  if (!j.is_object() || !j.contains("status") || !j["status"].is_string()) return std::nullopt;
  return run_status_from_string(j["status"].get<std::string>());
}

}  // namespace

bool job_finished(const Job& job) {
  const std::string eval_path = (fs::path(job.run_dir) / "eval.json").string();
  const json e = read_json_or_null(eval_path);
  return status_of(e).has_value() && output_current(eval_path, job.sequence_dir);
}

RunStatus finalize_status(const Job& job, bool timed_out, bool crashed, const std::string& how) {
  const std::string path = (fs::path(job.run_dir) / "status.json").string();
  json status = read_json_or_null(path);
  const std::optional<RunStatus> reported = status_of(status);
  const bool wrote_status = reported.has_value();
  if (!status.is_object()) status = json::object();
  // A job that said "not available" (a baseline without a binary) is honest even with exit != 0.
  const bool declared_na = reported == RunStatus::kNotAvailable;
  if (timed_out || (crashed && !declared_na) || !wrote_status) {
    if (wrote_status) status["reported_status"] = status["status"];
    status["status"] = to_string(timed_out ? RunStatus::kTimeout : RunStatus::kCrashed);
    status["message"] = (!wrote_status && !timed_out && !crashed) ? "the job wrote no status.json (" + how + ")"
                                                                   : "job " + how;
    status["log_tail"] = log_tail((fs::path(job.run_dir) / "job.log").string(), 2000);
  }
  status["sequence"] = job.sequence;
  status["config"] = job.config;
  status["job_exit"] = how;
  config::write_json_file(path, status);
  return *status_of(status);
}

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& o, const EvaluateFn& evaluate,
                                 Logger& log) {
  std::vector<JobOutcome> outcomes(jobs.size());
  std::vector<size_t> pending;
  size_t done = 0, failed = 0, skipped = 0;
  for (size_t i = 0; i < jobs.size(); ++i) {
    outcomes[i].job = jobs[i];
    if (!o.force && job_finished(jobs[i])) {
      const json e = read_json_or_null((fs::path(jobs[i].run_dir) / "eval.json").string());
      outcomes[i].status = *status_of(e);
      outcomes[i].skipped = true;
      ++skipped;
      continue;
    }
    pending.push_back(i);
  }
  if (skipped > 0) log.info("bench: {} of {} jobs already finished, skipped (use --force to rerun)", skipped, jobs.size());
  const size_t to_run = pending.size();
  const double start = now_ms();
  double run_seconds_total = 0.0;
  double last_report = start;

  size_t running = 0;
  auto status_line = [&]() {
    const double elapsed = (now_ms() - start) / 1000.0;
    std::string eta = "?";
    if (done > 0) {
      const double per_job = run_seconds_total / static_cast<double>(done);
      const double remaining = per_job * static_cast<double>(to_run - done) / std::max(1, o.jobs);
      eta = fmt_duration(std::max(0.0, remaining));
    }
    return fmt::format("done {}/{}, running {}, failed {}, elapsed {}, ~{} left", done, to_run, running, failed,
                       fmt_duration(elapsed), eta);
  };
  auto launch = [&](size_t k) {
    const Job& job = jobs[pending[k]];
    fs::remove_all(job.run_dir);
    fs::create_directories(job.run_dir);
    const std::string job_log = (fs::path(job.run_dir) / "job.log").string();
    std::ofstream(job_log) << "$ " << shell_join(job.argv) << "\n";
    if (!o.quiet) log.info("bench: start {}", job.id());
    ++running;
    ProcessOptions po;
    po.timeout_s = o.timeout_s;
    return std::make_unique<ChildProcess>(job.argv, job_log, po);
  };
  auto finished = [&](size_t k, const ProcessResult& r) {
    --running;
    const size_t i = pending[k];
    JobOutcome& out = outcomes[i];
    out.wall_s = r.wall_s;
    run_seconds_total += r.wall_s;
    out.status = finalize_status(jobs[i], r.timed_out, !r.ok(), r.describe());
    try {
      evaluate(jobs[i]);
      const json e = read_json_or_null((fs::path(jobs[i].run_dir) / "eval.json").string());
      if (const auto s = status_of(e)) out.status = *s;
      if (e.is_object() && e.contains("message") && e["message"].is_string()) out.message = e["message"];
    } catch (const std::exception& ex) {
      out.message = std::string("evaluation failed: ") + ex.what();
      log.error("bench: {}: {}", jobs[i].id(), out.message);
    }
    ++done;
    const bool bad = out.status == RunStatus::kCrashed || out.status == RunStatus::kTimeout;
    if (bad) ++failed;
    if (!o.quiet)
      log.info("bench: [{}/{}] {} -> {} ({}, {:.1f} s) | {}", done, to_run, jobs[i].id(), to_string(out.status), r.describe(),
               r.wall_s, status_line());
  };
  auto idle = [&](size_t) {
    if (!o.quiet && now_ms() - last_report > 30000) {
      last_report = now_ms();
      log.info("bench: {}", status_line());
    }
  };
  ProcessPool::run(pending.size(), o.jobs, launch, finished, idle);
  if (!o.quiet) log.info("bench: finished: {}", status_line());
  return outcomes;
}

}  // namespace vti::bench
