#include <filesystem>
#include <fstream>

#include "core/config/config.hpp"
#include "eval/report.hpp"
#include "eval/results.hpp"
#include "eval/tables.hpp"
#include "tests/eval/results_tree.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

namespace {

using test_tree::make_run;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tree() {
  const std::string root = vti::test::process_temp_dir("eval_tables_tree");
  make_run(root, "mono-rgb", "DAY-OUT", "ok", 1.5, 0.300, 0.9, 0.050);
  make_run(root, "stereo-rgb", "DAY-OUT", "ok", 1.0, 0.200, 0.5, 0.040);
  make_run(root, "stereo-tir", "DAY-OUT", "TF", 0, 0, 0, 0);
  make_run(root, "cross", "DAY-OUT", "ok", 0.5, 0.100, 0.5, 0.030);
  make_run(root, "cross-no-srw", "DAY-OUT", "ok", 0.7, 0.150, 0.6, 0.035);
  make_run(root, "mono-rgb", "NIGHT-OUT", "IF", 0, 0, 0, 0);
  make_run(root, "cross", "NIGHT-OUT", "ok", 0.8, 0.120, 0.4, 0.020);
  make_run(root, "orbslam3-stereo", "DAY-OUT", "ok", 2.0, 0.250, 1.0, 0.060,
           {{"method", "ORB-SLAM3"}, {"group", "Stereo RGB"}});
  make_run(root, "mystery", "DAY-OUT", "ok", 3.0, 0.500, 2.0, 0.090);
  // Broken inputs: reported, not dropped.
  fs::create_directories(fs::path(root) / "cross" / "GLARE-OUT");
  std::ofstream(fs::path(root) / "cross" / "GLARE-OUT" / "eval.json") << "{ not json";
  config::write_json_file((fs::path(root) / "cross" / "GLARE-OUT" / "status.json").string(), {{"status", "ok"}});
  fs::create_directories(fs::path(root) / "stereo-rgb" / "NIGHT-OUT");
  return root;
}

}  // namespace

TEST(EvalTables, RankRowMarksBestAndSecondAtPrintedPrecision) {
  EXPECT_EQ(rank_row({0.3, 0.1, 0.2, 0.5}, {true, true, true, true}, 3), (std::vector<int>{0, 1, 2, 0}));
  // 0.1004 and 0.1001 print the same at 3 decimals: both best; the next value is second.
  EXPECT_EQ(rank_row({0.1004, 0.1001, 0.2}, {true, true, true}, 3), (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(rank_row({9.0, 0.1, 0.2}, {false, true, false}, 3), (std::vector<int>{0, 1, 0}));
}

TEST(EvalTables, GatherReportsEveryBrokenInput) {
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(tree(), reg);
  EXPECT_EQ(rs.runs.size(), 11u);
  std::string all;
  for (const auto& w : rs.warnings) all += w + "\n";
  EXPECT_NE(all.find("malformed eval.json"), std::string::npos) << all;
  EXPECT_NE(all.find("missing status.json"), std::string::npos) << all;
  const RunRecord* orb = rs.find("orbslam3-stereo", "DAY-OUT");
  ASSERT_NE(orb, nullptr);
  EXPECT_EQ(orb->label, "ORB-SLAM3");
  EXPECT_EQ(orb->group, "Stereo RGB");
  EXPECT_EQ(rs.find("mystery", "DAY-OUT")->group, "Other");
  EXPECT_EQ(rs.find("stereo-tir", "DAY-OUT")->status_cell(), "TF");
  EXPECT_FALSE(rs.find("stereo-tir", "DAY-OUT")->has_metrics);
}

// A run that reported ok but whose trajectory the bench could not evaluate (e.g. a mono run that
// initialised too late to cover half the sequence): eval.json holds the bench's TF verdict, and
// the table shows TF, not n/a.
TEST(EvalTables, OkRunTheBenchCouldNotEvaluateIsTf) {
  const std::string root = vti::test::temp_dir("tables_unevaluable");
  make_run(root, "mono-rgb", "DAY-OUT", "ok", 0, 0, 0, 0);
  config::write_json_file(root + "/mono-rgb/DAY-OUT/eval.json",
                          nlohmann::json{{"status", "TF"}, {"evaluated", false}, {"error", "matched poses cover 38%"}});
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  const RunRecord* r = rs.find("mono-rgb", "DAY-OUT");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->status_cell(), "TF");
  EXPECT_FALSE(r->has_metrics);
  EXPECT_NE(r->note.find("38%"), std::string::npos);
}

TEST(EvalTables, MarkdownAndLatexLayout) {
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(tree(), reg);
  const MetricTable t = build_main_table(rs, reg);
  // Columns grouped in the paper's order, "Other" last.
  std::vector<std::string> cfgs;
  for (const auto& c : t.columns) cfgs.push_back(c.config);
  // Ablation variants (cross-no-srw) are left to the ablation table.
  EXPECT_EQ(cfgs, (std::vector<std::string>{"mono-rgb", "stereo-rgb", "orbslam3-stereo", "stereo-tir", "cross",
                                            "mystery"}));
  EXPECT_EQ(t.sequences, (std::vector<std::string>{"DAY-OUT", "NIGHT-OUT", "GLARE-OUT"}));
  const std::string md = render_markdown(t, rs, {});
  // DAY-OUT: cross best, stereo-rgb second; TF for stereo-tir.
  EXPECT_NE(md.find("| **DAY-OUT** | ATE Rot (deg) | 1.500 | <u>1.000</u> | 2.000 | TF | **0.500** | 3.000 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| ATE Trans (m) | 0.300 | <u>0.200</u> | 0.250 | TF | **0.100** | 0.500 |"),
            std::string::npos)
      << md;
  // RTE Rot tie between stereo-rgb and cross (0.5): both bold, the next value (0.9) second.
  EXPECT_NE(md.find("| RTE Rot (deg) | <u>0.900</u> | **0.500** | 1.000 | TF | **0.500** | 2.000 |"),
            std::string::npos)
      << md;
  // NIGHT-OUT: IF for mono, "-" for configs without a run, n/a for the empty stereo-rgb folder.
  EXPECT_NE(md.find("| **NIGHT-OUT** | ATE Rot (deg) | IF | n/a | not run | not run | **0.800** | not run |"),
            std::string::npos)
      << md;
  const std::string tex = render_latex(t, rs, {});
  EXPECT_NE(tex.find("\\multicolumn{2}{c}{Stereo RGB}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\textbf{0.100}"), std::string::npos);
  EXPECT_NE(tex.find("\\underline{0.200}"), std::string::npos);
  EXPECT_NE(tex.find("\\multirow{4}{*}{DAY-OUT}"), std::string::npos);
  EXPECT_NE(tex.find(" & TF"), std::string::npos);
  EXPECT_EQ(latex_escape("a_b & 5%"), "a\\_b \\& 5\\%");
}

TEST(EvalTables, ReportWritesAllFilesWithAblationRuntimeAndCsv) {
  const std::string root = tree();
  const std::string out = vti::test::temp_dir("eval_tables_out");
  ReportOptions o;
  o.plots = false;  // these runs have no trajectories; figures are tested in test_plot.cpp
  const ReportSummary s = write_report(root, out, o);
  EXPECT_EQ(s.n_runs, 11u);
  EXPECT_EQ(s.n_with_metrics, 7u);
  for (const char* f : {"results.md", "results.tex", "ablation.md", "ablation.tex", "runtime.md", "runtime.tex",
                        "results.csv", "warnings.txt"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const std::string ab = read(out + "/ablation.md");
  EXPECT_NE(ab.find("Full"), std::string::npos);
  EXPECT_NE(ab.find("w/o SRW"), std::string::npos);
  // All four variants, run or not; Table V's DAY-OUT and GLARE-OUT first.
  EXPECT_NE(ab.find("w/o priors"), std::string::npos);
  EXPECT_NE(ab.find("| **DAY-OUT** | ATE Rot (deg) | **0.500** | <u>0.700</u> | not run | not run |"),
            std::string::npos)
      << ab;
  EXPECT_LT(ab.find("**GLARE-OUT**"), ab.find("**NIGHT-OUT**")) << ab;
  const std::string rt = read(out + "/runtime.md");
  EXPECT_NE(rt.find("| Frontend tracking | 10.00 | 9.00 | 20.00 | 100 | 1 | 7.19 / 6.69 / 10.43 |"),
            std::string::npos)
      << rt;
  EXPECT_NE(rt.find("| Async RGB-TIR matching | n/a |"), std::string::npos) << rt;
  const std::string csv = read(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 12);  // header + 11 runs
  EXPECT_NE(csv.find("stereo-tir,Ours (stereo TIR),Stereo TIR,DAY-OUT,1,TF,TF,"), std::string::npos) << csv;
  for (const char* f : {"claims.md", "claims_summary.md", "landscapes.md", "paper.md", "paper.tex"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  // The paper's own numbers, in the same layout and marking (FACTS.md J).
  const std::string paper = read(out + "/paper.md");
  EXPECT_NE(paper.find("| **DAY-OUT** | ATE Rot (deg) | 6.758 | 2.440 | <u>2.432</u> | 2.647 | 5.719 | 7.343 | 3.027 | "
                       "TF | **2.269** |"),
            std::string::npos)
      << paper;
  EXPECT_NE(paper.find("| **GLARE-OUT** | ATE Rot (deg) | **2.058** | <u>2.991</u> |"), std::string::npos) << paper;
  const std::string md = read(out + "/results.md");
  EXPECT_NE(md.find(std::to_string(s.warnings.size()) + " input problem(s)"), std::string::npos);
  EXPECT_GE(s.warnings.size(), 2u);
}

}  // namespace vti::eval
