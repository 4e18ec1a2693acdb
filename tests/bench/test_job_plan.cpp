#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "eval/bench/job_plan.hpp"
#include "tests/support/test_support.hpp"

namespace vti::bench {
namespace {

BenchOptions options_with_configs(const std::string& dir, const std::vector<std::string>& names) {
  for (const auto& n : names) std::ofstream(dir + "/" + n + ".json") << "{}";
  BenchOptions o;
  o.profile = "smoke";
  o.configs_dir = dir;
  o.results_root = dir + "/results";
  o.sequences_root = dir + "/sequences";
  o.vti_binary = "/usr/bin/vti-test";
  return o;
}

TEST(BenchPlan, AllExpandsToExistingConfigsAndFiveSequences) {
  const auto dir = test::temp_dir("bench_plan_all");
  const auto o = options_with_configs(dir, {"stereo-rgb", "mono-rgb"});
  const auto jobs = plan_jobs(o);
  ASSERT_EQ(jobs.size(), 10u);
  EXPECT_EQ(jobs[0].config, "mono-rgb");  // table order, not file order
  EXPECT_EQ(jobs[0].sequence, "DAY-OUT");
  EXPECT_EQ(jobs[9].id(), "stereo-rgb/INOUT-TRANS");
  EXPECT_NE(jobs[0].run_dir.find("results/smoke/mono-rgb/DAY-OUT"), std::string::npos);
  EXPECT_NE(jobs[0].sequence_dir.find("sequences/smoke/DAY-OUT"), std::string::npos);
}

TEST(BenchPlan, UnknownNamesAreErrors) {
  const auto dir = test::temp_dir("bench_plan_unknown");
  auto o = options_with_configs(dir, {"stereo-rgb"});
  o.sequences = {"DAY-OUTT"};
  EXPECT_THROW(plan_jobs(o), Error);
  o.sequences = {};
  o.configs = {"stereo-rbg"};
  EXPECT_THROW(plan_jobs(o), Error);
  o.configs = {};
  o.profile = "medium";
  EXPECT_THROW(plan_jobs(o), Error);
}

TEST(BenchPlan, BaselinesExpandFromTheirConfig) {
  const auto dir = test::temp_dir("bench_plan_baselines");
  auto o = options_with_configs(dir, {});
  std::ofstream(dir + "/baselines.json")
      << R"({"systems": {"sysa": {"setups": ["stereo-rgb", "stereo-tir"]}, "sysb": {"setups": ["mono-rgb"]}}})";
  o.configs = {"none"};
  o.sequences = {"DAY-OUT"};
  o.baselines = {"sysa"};
  auto jobs = plan_jobs(o);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].config, "sysa-stereo-rgb");
  o.baselines = {"all"};
  EXPECT_EQ(plan_jobs(o).size(), 3u);
  o.baselines = {"sysa:mono-rgb"};
  EXPECT_THROW(plan_jobs(o), Error);
  o.baselines = {"sysc"};
  EXPECT_THROW(plan_jobs(o), Error);
}

TEST(BenchPlan, ListedJobsAreSelfContainedCommands) {
  const auto dir = test::temp_dir("bench_plan_list");
  auto o = options_with_configs(dir, {"stereo-rgb"});
  o.sequences = {"DAY-OUT", "NIGHT-OUT"};
  const auto lines = list_job_commands(o, plan_jobs(o));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("/usr/bin/vti-test bench --profile smoke --sequences DAY-OUT", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("--configs stereo-rgb"), std::string::npos);
  EXPECT_NE(lines[0].find("--no-tables"), std::string::npos);
  EXPECT_NE(lines[1].find("NIGHT-OUT"), std::string::npos);
}

TEST(BenchPlan, SeedsGiveOneJobPerSequenceAndSeedInTheirOwnFolders) {
  const auto dir = test::temp_dir("bench_plan_seeds");
  auto o = options_with_configs(dir, {"stereo-rgb"});
  o.sequences = {"DAY-OUT"};
  o.seeds = {3, 1, 2, 3};
  EXPECT_EQ(bench_seeds(o), (std::vector<uint64_t>{1, 2, 3}));
  const auto jobs = plan_jobs(o);
  ASSERT_EQ(jobs.size(), 3u);
  EXPECT_EQ(jobs[0].id(), "stereo-rgb/DAY-OUT");  // the default seed keeps the plain name
  EXPECT_EQ(jobs[1].id(), "stereo-rgb/DAY-OUT.seed2");
  EXPECT_EQ(jobs[2].seed, 3u);
  EXPECT_NE(jobs[2].sequence_dir.find("sequences/smoke/DAY-OUT.seed3"), std::string::npos) << jobs[2].sequence_dir;
  EXPECT_NE(jobs[2].run_dir.find("results/smoke/stereo-rgb/DAY-OUT.seed3"), std::string::npos) << jobs[2].run_dir;
  EXPECT_EQ(jobs[2].sequence, "DAY-OUT");
  const auto lines = list_job_commands(o, jobs);
  EXPECT_EQ(lines[0].find("--seeds"), std::string::npos) << lines[0];
  EXPECT_NE(lines[2].find("--sequences DAY-OUT --"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("--seeds 3"), std::string::npos) << lines[2];
}

TEST(BenchPlan, RuntimeJobsRunEachConfigInRealTimeOnDayOut) {
  const auto dir = test::temp_dir("bench_plan_runtime");
  auto o = options_with_configs(dir, {"stereo-rgb", "mono-rgb"});
  o.seeds = {1, 2};
  const auto jobs = plan_runtime_jobs(o);
  ASSERT_EQ(jobs.size(), 2u);
  for (const auto& j : jobs) {
    EXPECT_EQ(j.sequence, "DAY-OUT");
    EXPECT_EQ(j.seed, 1u);
    EXPECT_NE(j.run_dir.find("results/smoke/runtime/" + j.config + "/DAY-OUT"), std::string::npos) << j.run_dir;
    EXPECT_EQ(j.argv.back(), "realtime");
  }
  o.sequences = {"NIGHT-OUT"};
  ASSERT_EQ(plan_runtime_jobs(o).size(), 2u);
  EXPECT_EQ(plan_runtime_jobs(o)[0].sequence, "NIGHT-OUT");
  o.runtime_runs = false;
  EXPECT_TRUE(plan_runtime_jobs(o).empty());
}

}  // namespace
}  // namespace vti::bench
