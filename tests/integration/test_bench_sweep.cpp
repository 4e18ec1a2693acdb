// The CI ablation sweep: `vti bench --profile smoke` over all five sequences and every
// configuration that exists, through the same code path as the README's main command.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/support/test_support.hpp"
#include "core/common/source_dir.hpp"
#include "core/config/config.hpp"

namespace fs = std::filesystem;

namespace vti {
namespace {

const std::vector<std::string> kSequences{"DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"};

std::vector<std::string> existing_configs() {
  std::vector<std::string> out;
  for (const char* c : {"mono-rgb", "stereo-rgb", "stereo-tir", "cross", "cross-no-srw", "cross-no-priors",
                        "cross-rgb-only"})
    if (fs::exists(fs::path(vti::source_dir()) / "configs" / (std::string(c) + ".json"))) out.push_back(c);
  return out;
}

int run(const std::string& cmd) {
  std::fprintf(stderr, "$ %s\n", cmd.c_str());
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

using Row = std::map<std::string, std::string>;

std::map<std::string, Row> read_results_csv(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, Row> rows;
  std::string line;
  if (!std::getline(in, line)) return rows;
  const auto header = split_csv_line(line);
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    Row r;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) r[header[i]] = cells[i];
    rows[r["config"] + "/" + r["sequence"]] = r;
  }
  return rows;
}

using vti::test::slurp;

class BenchSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // CTest runs each case in its own process. The first one runs the sweep; the others reuse its
    // results through the bench's own resume, as long as they come from the same vti binary (a
    // rebuilt binary starts over). The sequence cache survives in the build folder; CI starts clean.
    const fs::path root = fs::path(vti::test::build_dir()) / "test_tmp" / "bench_sweep";
    const fs::path stamp_file = root / "vti_binary.stamp";
    const std::string stamp =
        std::to_string(fs::last_write_time(test::vti_binary()).time_since_epoch().count());
    if (slurp(stamp_file.string()) != stamp) {
      test::temp_dir("bench_sweep");
      std::ofstream(stamp_file) << stamp;
    }
    root_ = new std::string(root.string());
    seq_root_ = new std::string((fs::path(vti::test::build_dir()) / "test_cache" / "sequences").string());
    rc_ = run(test::vti_binary() + " bench --profile smoke --jobs 2 --out " + *root_ + "/results --seq-root " +
              *seq_root_ + " > " + *root_ + "/bench.out 2> " + *root_ + "/bench.err");
  }
  static std::string* root_;
  static std::string* seq_root_;
  static int rc_;
};
std::string* BenchSweep::root_ = nullptr;
std::string* BenchSweep::seq_root_ = nullptr;
int BenchSweep::rc_ = -1;

// The regression gate: every cell ends with the status tests/integration/expected_smoke.json
// records, and an ok cell's ATE stays under its bound (the file states the margin). A change
// either way fails: a better result is recorded deliberately, in the commit that brings it.
TEST_F(BenchSweep, EveryCellMatchesExpectedSmoke) {
  ASSERT_EQ(rc_, 0) << slurp(*root_ + "/bench.err");
  const auto configs = existing_configs();
  ASSERT_FALSE(configs.empty()) << "no estimator configuration exists in configs/";
  const auto expected =
      config::read_json_file(vti::source_dir() + "/tests/integration/expected_smoke.json").at("cells");
  const auto rows = read_results_csv(*root_ + "/results/smoke/tables/results.csv");
  std::string measured;  // the cells that differ, as expected_smoke.json entries
  for (const auto& c : configs)
    for (const auto& s : kSequences) {
      const std::string id = c + "/" + s;
      const auto it = rows.find(id);
      ASSERT_NE(it, rows.end()) << "no result row for " << id;
      const std::string status = it->second.at("status");
      const std::string log = *root_ + "/results/smoke/" + id + "/job.log";
      const double ate = status == "ok" ? std::stod(it->second.at("ate_trans_rmse_m")) : -1;
      const std::string entry = "\"" + id + "\": {\"status\": \"" + status + "\"" +
                                (ate >= 0 ? ", \"ate_trans_rmse_m\": " + std::to_string(ate) +
                                                ", \"ate_trans_bound_m\": " + std::to_string(1.5 * ate + 0.01)
                                          : std::string()) +
                                "}\n";
      if (!expected.contains(id)) {
        ADD_FAILURE() << id << " has no entry in expected_smoke.json (it ended " << status << ")";
        measured += entry;
        continue;
      }
      const auto& e = expected.at(id);
      const std::string want = e.at("status").get<std::string>();
      if (status != want) {
        ADD_FAILURE() << id << " ended " << status << ", expected " << want << ": see " << log;
        measured += entry;
      } else if (status == "ok" && ate > e.at("ate_trans_bound_m").get<double>()) {
        ADD_FAILURE() << id << " ATE " << ate << " m exceeds its bound " << e.at("ate_trans_bound_m").get<double>()
                      << " m (expected_smoke.json measured " << e.at("ate_trans_rmse_m").get<double>() << " m)";
        measured += entry;
      }
    }
  if (!measured.empty()) std::printf("measured now (for a deliberate update of expected_smoke.json):\n%s", measured.c_str());
}

TEST_F(BenchSweep, EveryCellIsAFiniteNumberOrTfIf) {
  ASSERT_EQ(rc_, 0);
  const auto rows = read_results_csv(*root_ + "/results/smoke/tables/results.csv");
  ASSERT_FALSE(rows.empty());
  for (const auto& [id, r] : rows) {
    const std::string cell = r.at("cell");
    if (cell == "value") {
      for (const char* k : {"ate_rot_rmse_deg", "ate_trans_rmse_m", "rte_rot_rmse_deg", "rte_trans_rmse_m"}) {
        char* end = nullptr;
        const double v = std::strtod(r.at(k).c_str(), &end);
        EXPECT_TRUE(end != r.at(k).c_str() && std::isfinite(v) && v >= 0) << id << " " << k << " = " << r.at(k);
      }
    } else {
      EXPECT_TRUE(cell == "TF" || cell == "IF") << id << " has cell '" << cell << "'";
    }
  }
}

TEST_F(BenchSweep, TablesNameEverySequenceAndConfiguration) {
  ASSERT_EQ(rc_, 0);
  const std::string md = slurp(*root_ + "/results/smoke/tables/results.md");
  const std::string tex = slurp(*root_ + "/results/smoke/tables/results.tex");
  ASSERT_FALSE(md.empty());
  ASSERT_FALSE(tex.empty());
  for (const auto& s : kSequences) {
    EXPECT_NE(md.find(s), std::string::npos) << s << " missing from results.md";
    EXPECT_NE(tex.find(s), std::string::npos) << s << " missing from results.tex";
  }
  const std::string csv = slurp(*root_ + "/results/smoke/tables/results.csv");
  for (const auto& c : existing_configs()) EXPECT_NE(csv.find(c), std::string::npos) << c;
  EXPECT_TRUE(fs::exists(*root_ + "/results/smoke/tables/runtime.md"));
}

TEST_F(BenchSweep, LandscapesRuntimeRunsClaimsAndTheFigureAreWritten) {
  ASSERT_EQ(rc_, 0);
  for (const auto& s : kSequences)
    EXPECT_TRUE(fs::exists(*root_ + "/results/smoke/landscapes/" + s + "/landscape.json")) << s;
  for (const char* f : {"ablation.md", "runtime.md", "landscapes.md", "landscapes.png", "claims.md", "claims_summary.md"})
    EXPECT_TRUE(fs::exists(*root_ + "/results/smoke/tables/" + f)) << f;
  const std::string landscapes = slurp(*root_ + "/results/smoke/tables/landscapes.md");
  for (const auto& s : kSequences) EXPECT_NE(landscapes.find(s), std::string::npos) << s;
  // The landscapes and runtime folders are never read as configurations.
  const std::string csv = slurp(*root_ + "/results/smoke/tables/results.csv");
  EXPECT_EQ(csv.find("\nlandscapes,"), std::string::npos);
  EXPECT_EQ(csv.find("\nruntime,"), std::string::npos);
  // The runtime table has the real-time runs (one per configuration, on DAY-OUT) first.
  const std::string runtime = slurp(*root_ + "/results/smoke/tables/runtime.md");
  for (const auto& c : existing_configs())
    EXPECT_TRUE(fs::exists(*root_ + "/results/smoke/runtime/" + c + "/DAY-OUT/stats.json")) << c;
  EXPECT_NE(runtime.find("real-time runs"), std::string::npos) << runtime;
  EXPECT_LT(runtime.find("real-time runs"), runtime.find("blocking runs")) << runtime;
}

TEST_F(BenchSweep, EveryRunExportsPointsAndEachTirSequenceGetsAMap) {
  ASSERT_EQ(rc_, 0);
  const auto rows = read_results_csv(*root_ + "/results/smoke/tables/results.csv");
  for (const auto& c : existing_configs())
    for (const auto& s : kSequences)
      EXPECT_TRUE(fs::exists(*root_ + "/results/smoke/" + c + "/" + s + "/points.ply")) << c << "/" << s;
  // The map figure of a sequence comes from its best TIR-hosted run; stereo-tir is one whenever ok.
  for (const auto& s : kSequences) {
    const auto it = rows.find("stereo-tir/" + s);
    if (it == rows.end() || it->second.at("status") != "ok") continue;
    EXPECT_TRUE(fs::exists(*root_ + "/results/smoke/plots/" + s + "_map.png")) << s;
    const std::string map = slurp(*root_ + "/results/smoke/maps/" + s + "/map.json");
    // The generator writes the radiometric block, so the bench's maps carry temperatures.
    EXPECT_NE(map.find("apparent temperature [K]"), std::string::npos) << s << ": " << map;
  }
}

TEST_F(BenchSweep, ListedJobReproducesTheSweepsResult) {
  ASSERT_EQ(rc_, 0);
  const auto configs = existing_configs();
  ASSERT_FALSE(configs.empty());
  const std::string dist = *root_ + "/distributed";
  const std::string list_file = *root_ + "/jobs.txt";
  ASSERT_EQ(run(test::vti_binary() + " bench --profile smoke --list-jobs --sequences DAY-OUT --configs " + configs[0] +
                " --out " + dist + " --seq-root " + *seq_root_ + " > " + list_file),
            0);
  const std::string jobs = slurp(list_file);
  ASSERT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 1) << jobs;
  ASSERT_EQ(run("sh " + list_file + " > " + *root_ + "/job.out 2>&1"), 0) << slurp(*root_ + "/job.out");
  ASSERT_EQ(run(test::vti_binary() + " tables --results " + dist + "/smoke --out " + dist + "/tables > /dev/null 2>&1"), 0);
  const auto merged = read_results_csv(dist + "/tables/results.csv");
  const auto sweep = read_results_csv(*root_ + "/results/smoke/tables/results.csv");
  const std::string id = configs[0] + "/DAY-OUT";
  ASSERT_TRUE(merged.count(id)) << "merged tables lack " << id;
  // Blocking mode is deterministic, so the distributed job gives the same numbers.
  for (const char* k : {"status", "cell", "ate_trans_rmse_m", "ate_rot_rmse_deg", "rte_trans_rmse_m"})
    EXPECT_EQ(merged.at(id).at(k), sweep.at(id).at(k)) << k;
}

}  // namespace
}  // namespace vti
