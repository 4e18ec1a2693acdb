// The paper's table layout, multi-seed cells and LaTeX structure, on hand-made results.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "eval/cells.hpp"
#include "eval/landscape_results.hpp"
#include "eval/report.hpp"
#include "eval/seeds.hpp"
#include "eval/tables.hpp"
#include "tests/eval/results_tree.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

namespace {

using test_tree::make_ok;
using test_tree::make_run;

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

std::string line_with(const std::string& text, const std::string& needle) {
  const size_t p = text.find(needle);
  if (p == std::string::npos) return "";
  const size_t b = text.rfind('\n', p) == std::string::npos ? 0 : text.rfind('\n', p) + 1;
  return text.substr(b, text.find('\n', p) - b);
}

}  // namespace

TEST(Seeds, FolderNamesRoundTrip) {
  EXPECT_EQ(seeded_sequence_name("DAY-OUT", 1), "DAY-OUT");
  EXPECT_EQ(seeded_sequence_name("DAY-OUT", 7), "DAY-OUT.seed7");
  EXPECT_EQ(split_seeded_name("DAY-OUT.seed7").sequence, "DAY-OUT");
  EXPECT_EQ(split_seeded_name("DAY-OUT.seed7").seed, 7u);
  EXPECT_EQ(split_seeded_name("DAY-OUT").seed, 1u);
  EXPECT_EQ(split_seeded_name("DAY-OUT.seedx").sequence, "DAY-OUT.seedx");  // not a seed suffix
  EXPECT_EQ(split_seeded_name("DAY-OUT.seed").sequence, "DAY-OUT.seed");
}

TEST(PaperLayout, FixedColumnsShowNotRunAndBaselinesSitInTheirGroups) {
  const std::string root = vti::test::temp_dir("paper_layout_columns");
  make_ok(root, "stereo-rgb", "DAY-OUT", 0.30);
  make_run(root, "orbslam3-stereo-rgb", "DAY-OUT", "ok", 2.0, 0.25, 1.0, 0.06,
           {{"method", "ORB-SLAM3"}, {"group", "Stereo RGB"}});
  make_run(root, "vins-fusion-stereo-rgb", "DAY-OUT", "n/a", 0, 0, 0, 0,
           {{"method", "VINS-Fusion"}, {"group", "Stereo RGB"}});
  make_run(root, "okvis2-stereo-tir", "DAY-OUT", "TF", 0, 0, 0, 0, {{"method", "OKVIS2"}, {"group", "Stereo TIR"}});
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  const MetricTable t = build_main_table(rs, reg);
  std::vector<std::string> cfgs;
  for (const auto& c : t.columns) cfgs.push_back(c.config);
  // Ours in every group even without a run; baselines where they ran, in the paper's order.
  EXPECT_EQ(cfgs, (std::vector<std::string>{"mono-rgb", "vins-fusion-stereo-rgb", "orbslam3-stereo-rgb", "stereo-rgb",
                                            "okvis2-stereo-tir", "stereo-tir", "cross"}));
  const std::string md = render_markdown(t, rs, {});
  EXPECT_NE(md.find("| ATE Trans (m) | not run | n/a | **0.250** | <u>0.300</u> | TF | not run | not run |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Cross-spectral<br>Ours"), std::string::npos) << md;
}

TEST(PaperLayout, SeveralSeedsGiveMeanAndSpreadAndOnlyCompleteCellsRank) {
  const std::string root = vti::test::temp_dir("paper_layout_seeds");
  make_ok(root, "stereo-rgb", "DAY-OUT", 0.10);
  make_ok(root, "stereo-rgb", "DAY-OUT.seed2", 0.20);
  make_ok(root, "stereo-rgb", "DAY-OUT.seed3", 0.30);
  make_ok(root, "stereo-tir", "DAY-OUT", 0.05);
  make_run(root, "stereo-tir", "DAY-OUT.seed2", "TF", 0, 0, 0, 0);
  make_ok(root, "stereo-tir", "DAY-OUT.seed3", 0.15);
  make_ok(root, "mono-rgb", "DAY-OUT", 0.40);
  make_ok(root, "mono-rgb", "DAY-OUT.seed2", 0.40);
  make_ok(root, "mono-rgb", "DAY-OUT.seed3", 0.40);
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  EXPECT_EQ(rs.sequences(), std::vector<std::string>{"DAY-OUT"});  // seeds are one sequence
  const CellStats rgb = cell_stats(rs, "stereo-rgb", "DAY-OUT", &RunRecord::ate_trans_m);
  EXPECT_EQ(rgb.n_runs, 3);
  EXPECT_NEAR(rgb.mean, 0.2, 1e-12);
  EXPECT_NEAR(rgb.sd, 0.1, 1e-12);  // sample deviation (n - 1)
  EXPECT_TRUE(rgb.complete());
  const CellStats tir = cell_stats(rs, "stereo-tir", "DAY-OUT", &RunRecord::ate_trans_m);
  EXPECT_FALSE(tir.complete());
  EXPECT_NEAR(tir.mean, 0.10, 1e-12);
  EXPECT_EQ(cell_text(tir, 3, CellMarkup::kMarkdown), "0.100 ± 0.071 (2/3; TF)");
  EXPECT_EQ(cell_text(rgb, 3, CellMarkup::kLatex), "0.200 $\\pm$ 0.100");
  const std::string md = render_markdown(build_main_table(rs, reg), rs, {});
  // stereo-tir's mean (0.100) is lowest but one seed failed: not ranked; stereo-rgb best, mono second.
  EXPECT_NE(md.find("| ATE Trans (m) | <u>0.400 ± 0.000</u> | **0.200 ± 0.100** | 0.100 ± 0.071 (2/3; TF) | not run |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Seeds in this tree: 3"), std::string::npos) << md;
  // Every seed failed alike: the status; differently: both.
  make_run(root, "cross", "DAY-OUT", "TF", 0, 0, 0, 0);
  make_run(root, "cross", "DAY-OUT.seed2", "IF", 0, 0, 0, 0);
  const ResultsSet rs2 = gather_results(root, reg);
  EXPECT_EQ(cell_text(cell_stats(rs2, "cross", "DAY-OUT", &RunRecord::ate_trans_m), 3, CellMarkup::kMarkdown), "TF/IF");
}

TEST(PaperLayout, LatexIsWellFormedBooktabs) {
  const std::string root = vti::test::temp_dir("paper_layout_latex");
  make_ok(root, "stereo-rgb", "DAY-OUT", 0.30);
  make_ok(root, "stereo-rgb", "DAY-OUT.seed2", 0.35);
  make_run(root, "stereo-tir", "NIGHT-OUT", "TF", 0, 0, 0, 0);
  make_run(root, "okvis2-stereo-rgb", "DAY-OUT", "ok", 2.0, 0.25, 1.0, 0.06, {{"method", "OKVIS2_x&y"}});
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  for (const MetricTable& t : {build_main_table(rs, reg), build_ablation_table(rs)}) {
    const std::string tex = render_latex(t, rs, {});
    EXPECT_EQ(count(tex, "\\begin{table*}"), 1u);
    EXPECT_EQ(count(tex, "\\end{table*}"), 1u);
    EXPECT_EQ(count(tex, "\\begin{tabular}"), 1u);
    EXPECT_EQ(count(tex, "\\end{tabular}"), 1u);
    EXPECT_EQ(count(tex, "\\toprule"), 1u);
    EXPECT_EQ(count(tex, "\\bottomrule"), 1u);
    EXPECT_EQ(count(tex, "\\midrule"), t.sequences.size());  // after the header and between sequences
    EXPECT_EQ(std::count(tex.begin(), tex.end(), '{'), std::count(tex.begin(), tex.end(), '}')) << tex;
    EXPECT_EQ(count(tex, "$") % 2, 0u) << tex;
    EXPECT_EQ(tex.find("x&y"), std::string::npos) << "unescaped & in a label";
    // Column spec: two label columns plus one per table column; every body row has that many cells.
    const size_t ncols = 2 + t.columns.size();
    EXPECT_NE(tex.find("\\begin{tabular}{ll" + std::string(t.columns.size(), 'c') + "}"), std::string::npos) << tex;
    std::istringstream in(tex);
    std::string line;
    size_t rows = 0, spans = 0;
    while (std::getline(in, line)) {
      if (line.find("\\multicolumn") != std::string::npos) {
        for (size_t p = line.find("\\multicolumn{"); p != std::string::npos; p = line.find("\\multicolumn{", p + 1))
          spans += std::stoul(line.substr(p + 13));
        continue;
      }
      if (line.size() < 3 || line.substr(line.size() - 2) != "\\\\" || line.find("[2pt]") != std::string::npos) continue;
      size_t amps = 0;
      for (size_t i = 0; i < line.size(); ++i)
        if (line[i] == '&' && (i == 0 || line[i - 1] != '\\')) ++amps;
      EXPECT_EQ(amps + 1, ncols) << line;
      ++rows;
    }
    EXPECT_EQ(spans, t.columns.size()) << "group spans must cover every column";
    EXPECT_EQ(rows, 1 + 4 * t.sequences.size());  // header row + four metric rows per sequence
  }
}

TEST(PaperLayout, RuntimeTableSaysWhichModeEachFigureComesFrom) {
  const std::string root = vti::test::temp_dir("paper_layout_runtime");
  make_run(root, "stereo-rgb", "DAY-OUT", "ok", 1, 0.1, 1, 0.01, {}, "blocking");
  make_run(root, "stereo-rgb", "NIGHT-OUT", "ok", 1, 0.1, 1, 0.01, {}, "realtime");
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  const std::string md = render_runtime_markdown(rs, reg);
  const size_t rt = md.find("### Ours (stereo RGB): real-time runs");
  const size_t bl = md.find("### Ours (stereo RGB): blocking runs");
  ASSERT_NE(rt, std::string::npos) << md;
  ASSERT_NE(bl, std::string::npos) << md;
  EXPECT_LT(rt, bl) << "real-time figures first";
  EXPECT_NE(md.find("| Async RGB-TIR matching | n/a | n/a | n/a | 0 | 0 | 107.64 / 106.48 / 118.06 |"), std::string::npos)
      << md;
  const std::string tex = render_runtime_latex(rs, reg);
  EXPECT_NE(tex.find("Ours (stereo RGB) (realtime)"), std::string::npos) << tex;
}

TEST(PaperLayout, RuntimeFolderFeedsTheRuntimeTableOnly) {
  const std::string root = vti::test::temp_dir("paper_layout_runtime_folder");
  make_run(root, "stereo-rgb", "DAY-OUT", "ok", 1, 0.1, 1, 0.01, {}, "blocking");
  make_run(root + "/runtime", "stereo-rgb", "DAY-OUT", "ok", 1, 0.1, 1, 0.01, {}, "realtime");
  // No marker: the folder name alone keeps it out of the tables.
  const std::string out = vti::test::temp_dir("paper_layout_runtime_folder_out");
  ReportOptions o;
  o.plots = false;
  const ReportSummary s = write_report(root, out, o);
  EXPECT_EQ(s.n_runs, 1u);  // the real-time run is not a table cell
  std::ifstream in(out + "/runtime.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("### Ours (stereo RGB): real-time runs"), std::string::npos) << md;
  EXPECT_NE(md.find("### Ours (stereo RGB): blocking runs"), std::string::npos) << md;
}

namespace {
void write_landscape(const std::string& dir, double srw_width, double rgb_width, double srw_argmin = 0.0) {
  fs::create_directories(dir);
  auto curve = [](double width, double argmin, double curvature) {
    return nlohmann::json{{"argmin_deg", argmin}, {"curvature", curvature}, {"half_width_deg", width},
                          {"depth", 0.5},         {"bounded", true},        {"min", 0.5},
                          {"max", 1.0}};
  };
  nlohmann::json j;
  j["curves"]["rgb"] = curve(rgb_width, 0.0, 0.1);
  j["curves"]["tir"] = curve(3.0, 0.25, 0.05);
  j["curves"]["naive"] = curve(2.5, 0.0, 0.08);
  j["curves"]["srw"] = curve(srw_width, srw_argmin, 0.2);
  config::write_json_file(dir + "/landscape.json", j);
  cv::imwrite(dir + "/landscape.png", cv::Mat(20, 30, CV_8UC3, cv::Scalar(0, 0, 255)));
}
}  // namespace

TEST(Landscapes, GatheredIntoATableAFigureAndNeverAConfig) {
  const std::string root = vti::test::temp_dir("paper_layout_landscapes");
  make_ok(root, "stereo-rgb", "DAY-OUT", 0.30);
  const std::string ls = root + "/landscapes";
  write_landscape(ls + "/DAY-OUT", 1.0, 2.0);
  write_landscape(ls + "/DAY-OUT.seed2", 1.2, 2.2);
  write_landscape(ls + "/NIGHT-OUT", 4.0, 2.0, 3.0);  // minimum far from the truth: no basin there
  std::ofstream(ls + "/" + kLandscapesMarker) << "x\n";
  const LandscapeSet set = gather_landscapes(ls);
  ASSERT_EQ(set.records.size(), 3u);
  EXPECT_TRUE(set.warnings.empty());
  const CellStats w = landscape_cell(set, "DAY-OUT", "srw", "half_width_deg");
  EXPECT_EQ(w.n_runs, 2);
  EXPECT_NEAR(w.mean, 1.1, 1e-12);
  EXPECT_TRUE(has_basin(set.find_all("DAY-OUT")[0]->curves.at("srw")));
  EXPECT_FALSE(has_basin(set.find_all("NIGHT-OUT")[0]->curves.at("srw")));
  const std::string md = render_landscape_markdown(set);
  EXPECT_NE(md.find("| **DAY-OUT** | rgb | 2.100 ± 0.141 |"), std::string::npos) << md;
  EXPECT_NE(line_with(md, "| **NIGHT-OUT** | rgb").empty(), true) << md;
  EXPECT_NE(md.find("| srw | 4.000 | 0.200 | 3.000 | 0.500 | no |"), std::string::npos) << md;
  // The report: landscapes.md and the figure (one panel per sequence, default seed), and the
  // landscapes folder is not a configuration.
  const std::string out = vti::test::temp_dir("paper_layout_landscapes_out");
  ReportOptions o;
  o.plots = false;
  const ReportSummary s = write_report(root, out, o);
  EXPECT_EQ(s.n_runs, 1u);
  const cv::Mat fig = cv::imread(out + "/landscapes.png");
  ASSERT_FALSE(fig.empty());
  EXPECT_EQ(fig.cols, 60);  // two panels side by side
  EXPECT_EQ(fig.rows, 20);
}

}  // namespace vti::eval
