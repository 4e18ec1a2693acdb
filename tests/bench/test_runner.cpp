// The runner contains crashes and hangs, records them, and resumes finished jobs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/config/config.hpp"
#include "eval/bench/runner.hpp"
#include "eval/bench/sequence_cache.hpp"
#include "sequences/generate.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::bench {
namespace {

Job shell_job(const std::string& root, const std::string& name, const std::string& script) {
  Job j;
  j.kind = "estimator";
  j.config = "fake";
  j.sequence = name;
  j.run_dir = root + "/fake/" + name;
  j.argv = {"/bin/sh", "-c", script};
  return j;
}

// Stands in for the evaluation: copies the final status into eval.json.
void copy_status(const Job& job) {
  const auto status = config::read_json_file(job.run_dir + "/status.json");
  config::write_json_file(job.run_dir + "/eval.json", {{"status", status["status"]}});
}

std::string ok_script(const std::string& run_dir) {
  return "echo working; printf '{\"status\": \"ok\", \"initialised\": true}' > " + run_dir + "/status.json";
}

TEST(BenchRunner, CrashAndHangAreRecordedAndTheRestFinish) {
  const std::string root = test::temp_dir("bench_runner_crash");
  std::vector<Job> jobs;
  jobs.push_back(shell_job(root, "good1", ""));
  jobs.back().argv[2] = ok_script(jobs.back().run_dir);
  jobs.push_back(shell_job(root, "crash", "echo about to crash; kill -SEGV $$"));
  jobs.push_back(shell_job(root, "hang", "sleep 60"));
  jobs.push_back(shell_job(root, "nostatus", "exit 0"));
  jobs.push_back(shell_job(root, "good2", ""));
  jobs.back().argv[2] = ok_script(jobs.back().run_dir);
  RunnerOptions o;
  o.jobs = 2;
  o.timeout_s = 1.5;
  o.quiet = true;
  const auto outcomes = run_jobs(jobs, o, copy_status, Logger::silent());
  ASSERT_EQ(outcomes.size(), 5u);
  EXPECT_EQ(outcomes[0].status, vti::RunStatus::kOk);
  EXPECT_EQ(outcomes[1].status, vti::RunStatus::kCrashed);
  EXPECT_EQ(outcomes[2].status, vti::RunStatus::kTimeout);
  EXPECT_EQ(outcomes[3].status, vti::RunStatus::kCrashed);  // exit 0 without a status is not a success
  EXPECT_EQ(outcomes[4].status, vti::RunStatus::kOk);
  EXPECT_LT(outcomes[2].wall_s, 10.0);
  const auto crash = config::read_json_file(jobs[1].run_dir + "/status.json");
  EXPECT_NE(crash["job_exit"].get<std::string>().find("signal 11"), std::string::npos);
  EXPECT_NE(crash["log_tail"].get<std::string>().find("about to crash"), std::string::npos);
}

TEST(BenchRunner, ResumeSkipsFinishedJobsUnlessForced) {
  const std::string root = test::temp_dir("bench_runner_resume");
  std::vector<Job> jobs;
  for (const char* name : {"a", "b", "c"}) {
    jobs.push_back(shell_job(root, name, ""));
    // Each run appends to a counter file outside its run folder, so reruns are visible.
    jobs.back().argv[2] = ok_script(jobs.back().run_dir) + "; echo x >> " + root + "/count_" + name;
  }
  RunnerOptions o;
  o.quiet = true;
  run_jobs(jobs, o, copy_status, Logger::silent());
  fs::remove(jobs[1].run_dir + "/eval.json");  // b is unfinished now
  const auto second = run_jobs(jobs, o, copy_status, Logger::silent());
  EXPECT_TRUE(second[0].skipped);
  EXPECT_FALSE(second[1].skipped);
  EXPECT_TRUE(second[2].skipped);
  EXPECT_EQ(second[0].status, vti::RunStatus::kOk);
  auto lines = [&](const char* name) {
    std::ifstream in(root + "/count_" + name);
    int n = 0;
    std::string l;
    while (std::getline(in, l)) ++n;
    return n;
  };
  EXPECT_EQ(lines("a"), 1);
  EXPECT_EQ(lines("b"), 2);
  o.force = true;
  run_jobs(jobs, o, copy_status, Logger::silent());
  EXPECT_EQ(lines("a"), 2);
}

TEST(BenchRunner, MalformedEvalJsonCountsAsUnfinished) {
  const std::string root = test::temp_dir("bench_runner_malformed");
  Job j = shell_job(root, "m", "");
  j.argv[2] = ok_script(j.run_dir);
  RunnerOptions o;
  o.quiet = true;
  run_jobs({j}, o, copy_status, Logger::silent());
  EXPECT_TRUE(job_finished(j));
  std::ofstream(j.run_dir + "/eval.json") << "{ truncated";
  EXPECT_FALSE(job_finished(j));
}

/// A sequence folder that looks complete, written by generator `version`.
void fake_sequence(const std::string& dir, const std::string& version) {
  fs::create_directories(dir + "/mav0/imu0");
  std::ofstream(dir + "/mav0/imu0/data.csv") << "#timestamp\n";
  config::write_json_file(dir + "/sequence.json", {{"name", "S"}, {"generator_version", version}});
}

TEST(BenchRunner, OtherGeneratorVersionIsStaleAndSoAreRunsOlderThanTheirSequence) {
  const std::string root = test::temp_dir("bench_runner_stale");
  const std::string seq = root + "/seq/S";
  fake_sequence(seq, sequences::kGeneratorVersion);
  EXPECT_TRUE(sequence_current(seq));
  fake_sequence(seq, "vti-sequences 0.9");
  EXPECT_TRUE(sequence_complete(seq));
  EXPECT_FALSE(sequence_current(seq));
  Job j = shell_job(root, "s", "");
  j.sequence_dir = seq;
  j.argv[2] = ok_script(j.run_dir);
  RunnerOptions o;
  o.quiet = true;
  run_jobs({j}, o, copy_status, Logger::silent());
  EXPECT_TRUE(job_finished(j));
  // The sequence is generated again after the run: the run no longer counts as finished.
  fs::last_write_time(seq + "/sequence.json", fs::last_write_time(j.run_dir + "/eval.json") + std::chrono::seconds(5));
  EXPECT_FALSE(job_finished(j));
  EXPECT_FALSE(output_current(j.run_dir + "/eval.json", seq));
  EXPECT_FALSE(output_current(root + "/no_such_file", seq));
}

}  // namespace
}  // namespace vti::bench
