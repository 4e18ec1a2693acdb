// The bench's landscape step: one child per sequence and seed, cached, failures counted.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/child_process.hpp"
#include "eval/bench/landscapes.hpp"
#include "eval/landscape_results.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::bench {
namespace {

// Stands in for `vti`: `landscape --sequence SEQ --out DIR` writes DIR/landscape.json, except
// for a sequence whose name contains FAIL.
std::string fake_vti(const std::string& dir) {
  const std::string path = dir + "/fake_vti.sh";
  std::ofstream(path) << "#!/bin/sh\ncase \"$3\" in *FAIL*) exit 3;; esac\n"
                         "echo \"{\\\"curves\\\": {}, \\\"sequence\\\": \\\"$3\\\"}\" > \"$5/landscape.json\"\n";
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

}  // namespace

TEST(BenchLandscapes, ComputedOncePerSequenceAndSeedThenCached) {
  const std::string dir = test::temp_dir("bench_landscapes");
  BenchOptions o;
  o.profile = "smoke";
  o.results_root = dir + "/results";
  o.sequences_root = dir + "/sequences";
  o.jobs = 2;
  const std::vector<SequenceRequest> seqs{{"DAY-OUT", 1}, {"DAY-OUT", 2}, {"NIGHT-OUT", 1}};
  const std::string vti = fake_vti(dir);
  const auto first = run_landscapes(vti, o, seqs, Logger::silent());
  EXPECT_EQ(first.computed, 3);
  EXPECT_EQ(first.cached, 0);
  EXPECT_EQ(first.failed, 0);
  const std::string root = landscapes_dir(o);
  EXPECT_TRUE(fs::exists(root + "/DAY-OUT.seed2/landscape.json"));
  EXPECT_TRUE(fs::exists(root + "/" + eval::kLandscapesMarker));
  const auto second = run_landscapes(vti, o, seqs, Logger::silent());
  EXPECT_EQ(second.computed, 0);
  EXPECT_EQ(second.cached, 3);
  o.force = true;
  EXPECT_EQ(run_landscapes(vti, o, {{"DAY-OUT", 1}}, Logger::silent()).computed, 1);
  o.force = false;
  const auto bad = run_landscapes(vti, o, {{"FAIL-SEQ", 1}}, Logger::silent());
  EXPECT_EQ(bad.failed, 1);
  EXPECT_FALSE(fs::exists(root + "/FAIL-SEQ/landscape.json"));
}

TEST(ChildProcess, ReportsExitSignalTimeoutAndExecFailure) {
  const std::string dir = test::temp_dir("child_process");
  const std::string log = dir + "/log.txt";
  EXPECT_TRUE(run_process({"/bin/sh", "-c", "echo hi"}, log).ok());
  EXPECT_EQ(run_process({"/bin/sh", "-c", "exit 4"}, log).exit_code, 4);
  EXPECT_EQ(run_process({"/bin/sh", "-c", "kill -9 $$"}, log).signal, 9);
  ProcessOptions limit;
  limit.timeout_s = 0.2;
  const ProcessResult hang = run_process({"/bin/sh", "-c", "sleep 30"}, log, limit);
  EXPECT_TRUE(hang.timed_out);
  EXPECT_LT(hang.wall_s, 5.0);
  const ProcessResult missing = run_process({"/nonexistent/program"}, log);
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.describe().find("could not start"), std::string::npos) << missing.describe();
  ProcessOptions in_dir;
  in_dir.cwd = dir;
  EXPECT_TRUE(run_process({"/bin/sh", "-c", "pwd > where.txt"}, log, in_dir).ok());
  std::ifstream where(dir + "/where.txt");
  std::string w;
  std::getline(where, w);
  EXPECT_EQ(fs::canonical(w), fs::canonical(dir));
  std::ifstream in(log);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "hi");  // stdout goes to the log
}

}  // namespace vti::bench
