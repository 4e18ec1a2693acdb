// The claims' verdict logic (supported / refuted / cannot tell) on hand-made cells and results.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "eval/claims.hpp"
#include "eval/report.hpp"
#include "tests/eval/results_tree.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

namespace {

using test_tree::make_ok;
using test_tree::make_run;

CellStats cell(std::vector<double> values, std::vector<RunStatus> failures = {}) {
  CellStats c = summarise_values(std::move(values));
  c.n_runs = static_cast<int>(c.values.size() + failures.size());
  c.failures = std::move(failures);
  return c;
}

const ClaimResult& find(const std::vector<ClaimResult>& results, const std::string& id) {
  for (const auto& r : results)
    if (r.claim->id == id) return r;
  throw std::runtime_error("no claim " + id);
}

}  // namespace

TEST(ClaimsLogic, LessIsSupportedRefutedOrCannotTell) {
  EXPECT_EQ(judge(Relation::kLess, cell({0.2}), cell({0.3})).verdict, Verdict::kSupported);
  EXPECT_EQ(judge(Relation::kLess, cell({0.4}), cell({0.3})).verdict, Verdict::kRefuted);
  EXPECT_EQ(judge(Relation::kGreater, cell({0.4}), cell({0.3})).verdict, Verdict::kSupported);
  EXPECT_EQ(judge(Relation::kLess, cell({0.3}), cell({0.3})).verdict, Verdict::kCannotTell);
  // A missing cell, a TF or IF run: no verdict.
  EXPECT_EQ(judge(Relation::kLess, cell({0.2}), CellStats{}).verdict, Verdict::kCannotTell);
  EXPECT_EQ(judge(Relation::kLess, cell({}, {RunStatus::kTrackingFailure}), cell({0.3})).verdict, Verdict::kCannotTell);
  EXPECT_EQ(judge(Relation::kLess, cell({0.2}), cell({}, {RunStatus::kInitFailure})).verdict, Verdict::kCannotTell);
  // One seed of three failed: not every seed has a number.
  EXPECT_EQ(judge(Relation::kLess, cell({0.1, 0.1}, {RunStatus::kTrackingFailure}), cell({0.3})).verdict,
            Verdict::kCannotTell);
}

TEST(ClaimsLogic, SeveralSeedsNeedADifferenceBeyondTheSpread) {
  // Means 0.20 and 0.25, deviations 0.1 each: the difference is inside sqrt(0.1^2 + 0.1^2).
  const ComparisonResult inside = judge(Relation::kLess, cell({0.1, 0.2, 0.3}), cell({0.15, 0.25, 0.35}));
  EXPECT_EQ(inside.verdict, Verdict::kCannotTell);
  EXPECT_NE(inside.reason.find("spread"), std::string::npos) << inside.reason;
  EXPECT_EQ(judge(Relation::kLess, cell({0.10, 0.11, 0.12}), cell({0.30, 0.31, 0.32})).verdict, Verdict::kSupported);
  EXPECT_EQ(judge(Relation::kLess, cell({0.30, 0.31, 0.32}), cell({0.10, 0.11, 0.12})).verdict, Verdict::kRefuted);
}

TEST(ClaimsLogic, BeatsAndCompletesCountAFailedOpponent) {
  EXPECT_EQ(judge(Relation::kBeats, cell({0.5}), cell({}, {RunStatus::kTrackingFailure})).verdict, Verdict::kSupported);
  EXPECT_EQ(judge(Relation::kBeats, cell({0.5}), cell({0.4})).verdict, Verdict::kRefuted);
  // Not installed (n/a) is not a failure of the method: no verdict.
  EXPECT_EQ(judge(Relation::kBeats, cell({0.5}), cell({}, {RunStatus::kNotAvailable})).verdict, Verdict::kCannotTell);
  EXPECT_EQ(judge(Relation::kBeats, cell({}, {RunStatus::kTrackingFailure}), cell({}, {RunStatus::kTrackingFailure}))
                .verdict,
            Verdict::kCannotTell);
  EXPECT_EQ(judge(Relation::kCompletesWhereFails, cell({0.9}), cell({}, {RunStatus::kInitFailure})).verdict,
            Verdict::kSupported);
  EXPECT_EQ(judge(Relation::kCompletesWhereFails, cell({0.9}), cell({0.5})).verdict, Verdict::kRefuted);
  EXPECT_EQ(judge(Relation::kCompletesWhereFails, cell({}, {RunStatus::kTrackingFailure}),
                  cell({}, {RunStatus::kInitFailure}))
                .verdict,
            Verdict::kRefuted);
  EXPECT_EQ(judge(Relation::kCompletesWhereFails, cell({0.9}), CellStats{}).verdict, Verdict::kCannotTell);
}

TEST(ClaimsLogic, CombineAndBasins) {
  EXPECT_EQ(combine({Verdict::kSupported, Verdict::kSupported}), Verdict::kSupported);
  EXPECT_EQ(combine({Verdict::kSupported, Verdict::kCannotTell}), Verdict::kCannotTell);
  EXPECT_EQ(combine({Verdict::kCannotTell, Verdict::kRefuted}), Verdict::kRefuted);
  EXPECT_EQ(combine({}), Verdict::kCannotTell);
  EXPECT_EQ(judge_basin(3, 3).verdict, Verdict::kSupported);
  EXPECT_EQ(judge_basin(3, 0).verdict, Verdict::kRefuted);
  EXPECT_EQ(judge_basin(3, 2).verdict, Verdict::kCannotTell);
  EXPECT_EQ(judge_basin(0, 0).verdict, Verdict::kCannotTell);
}

TEST(ClaimsLogic, EveryClaimNamesCellsThatExist) {
  ASSERT_GE(paper_claims().size(), 9u);
  for (const auto& c : paper_claims()) {
    EXPECT_FALSE(c.comparisons.empty()) << c.id;
    for (const auto& cmp : c.comparisons) EXPECT_FALSE(cmp.sequence.empty()) << c.id;
  }
  // The cross-spectral configurations do not exist: every claim on them cannot tell.
  const std::string root = vti::test::temp_dir("claims_nothing");
  make_ok(root, "stereo-rgb", "DAY-OUT", 0.3);
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  const LandscapeSet none;
  for (const auto& r : evaluate_claims(paper_claims(), {rs, none})) EXPECT_EQ(r.verdict, Verdict::kCannotTell) << r.claim->id;
}

TEST(ClaimsReport, VerdictsFromHandMadeResults) {
  const std::string root = vti::test::temp_dir("claims_tree");
  // SRW lowers ATE on DAY-OUT (supported), not on GLARE-OUT (refuted).
  make_ok(root, "cross", "DAY-OUT", 0.20, 2.0);
  make_ok(root, "cross-no-srw", "DAY-OUT", 0.30, 2.5);
  make_ok(root, "cross", "GLARE-OUT", 0.50, 2.0);
  make_ok(root, "cross-no-srw", "GLARE-OUT", 0.40, 2.5);
  // TIR-NOISE-IN: cross completes, both thermal stereo baselines fail.
  make_ok(root, "cross", "TIR-NOISE-IN", 0.9);
  make_run(root, "orbslam3-stereo-tir", "TIR-NOISE-IN", "IF", 0, 0, 0, 0, {{"method", "ORB-SLAM3"}});
  make_run(root, "okvis2-stereo-tir", "TIR-NOISE-IN", "TF", 0, 0, 0, 0, {{"method", "OKVIS2"}});
  // NIGHT-OUT: three seeds each, cross and ORB-SLAM3 within the spread; the rest not run.
  for (const auto& [folder, a, b] : std::vector<std::tuple<std::string, double, double>>{
           {"NIGHT-OUT", 0.30, 0.32}, {"NIGHT-OUT.seed2", 0.40, 0.28}, {"NIGHT-OUT.seed3", 0.35, 0.40}}) {
    make_ok(root, "cross", folder, a);
    make_ok(root, "orbslam3-stereo-rgb", folder, b);
  }
  const std::string out = vti::test::temp_dir("claims_tree_out");
  ReportOptions o;
  o.plots = false;
  write_report(root, out, o);
  GroupRegistry reg = GroupRegistry::defaults();
  const ResultsSet rs = gather_results(root, reg);
  const LandscapeSet none;
  const auto results = evaluate_claims(paper_claims(), {rs, none});
  EXPECT_EQ(find(results, "srw-lowers-ate-day-out").verdict, Verdict::kSupported);
  EXPECT_EQ(find(results, "srw-lowers-ate-glare-out").verdict, Verdict::kRefuted);
  EXPECT_EQ(find(results, "completes-tir-noise-in").verdict, Verdict::kSupported);
  const ClaimResult& night = find(results, "best-ate-night-out");
  EXPECT_EQ(night.verdict, Verdict::kCannotTell);
  bool saw_spread = false;
  for (const auto& c : night.comparisons) saw_spread |= c.reason.find("spread") != std::string::npos;
  EXPECT_TRUE(saw_spread);
  // claims.md puts the paper's numbers beside this run's; the summary has one line per claim.
  std::ifstream in(out + "/claims.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("| 0.234 vs 0.350 | 0.200 vs 0.300 | **supported** |"), std::string::npos) << md;
  EXPECT_NE(md.find("## srw-lowers-ate-glare-out: refuted"), std::string::npos) << md;
  std::ifstream sin(out + "/claims_summary.md");
  const std::string summary((std::istreambuf_iterator<char>(sin)), std::istreambuf_iterator<char>());
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), static_cast<long>(2 + paper_claims().size())) << summary;
  EXPECT_NE(summary.find("2 supported, 1 refuted, " + std::to_string(paper_claims().size() - 3) + " cannot tell"),
            std::string::npos)
      << summary;
}

TEST(ClaimsReport, BasinClaimsReadTheLandscapes) {
  LandscapeSet set;
  auto rec = [](const std::string& seq, double srw_w, double rgb_w, double naive_w, double srw_curv, double rgb_curv) {
    LandscapeRecord r;
    r.sequence = seq;
    auto c = [](double w, double curv) {
      CurveSummary s;
      s.argmin_deg = 0.0;
      s.half_width_deg = w;
      s.curvature = curv;
      s.depth = 0.5;
      s.bounded = true;
      return s;
    };
    r.curves["srw"] = c(srw_w, srw_curv);
    r.curves["rgb"] = c(rgb_w, rgb_curv);
    r.curves["naive"] = c(naive_w, 0.1);
    r.curves["tir"] = c(3.0, 0.1);
    return r;
  };
  set.records.push_back(rec("DAY-OUT", 1.0, 2.0, 1.5, 0.3, 0.1));
  set.records.push_back(rec("NIGHT-OUT", 2.0, 1.0, 1.5, 0.1, 0.2));  // SRW wider than naive: refuted
  set.records.push_back(rec("GLARE-OUT", 1.0, 1.0, 1.5, 0.1, 0.2));
  set.records.push_back(rec("TIR-NOISE-IN", 1.0, 1.0, 1.5, 0.1, 0.2));
  const ResultsSet empty;
  const auto results = evaluate_claims(paper_claims(), {empty, set});
  EXPECT_EQ(find(results, "basin-sharper-day-out").verdict, Verdict::kSupported);
  const ClaimResult& keeps = find(results, "srw-keeps-basin");
  EXPECT_EQ(keeps.verdict, Verdict::kRefuted);
  int basins_supported = 0;
  for (size_t i = 0; i < keeps.claim->comparisons.size(); ++i)
    if (keeps.claim->comparisons[i].relation == Relation::kHasBasin)
      basins_supported += keeps.comparisons[i].verdict == Verdict::kSupported ? 1 : 0;
  EXPECT_EQ(basins_supported, 3);
}

}  // namespace vti::eval
