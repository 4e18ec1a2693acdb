#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/config/config.hpp"
#include "eval/figures.hpp"
#include "eval/plot.hpp"
#include "eval/report.hpp"
#include "eval/run_eval.hpp"
#include "tests/eval/eval_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

TEST(EvalPlot, NiceTicksCoverTheRangeWithRoundSteps) {
  const auto t = nice_ticks(0.03, 9.7, 6);
  ASSERT_GE(t.size(), 4u);
  EXPECT_NEAR(t[1] - t[0], 2.0, 1e-12);
  EXPECT_GE(t.front(), 0.03 - 1e-12);
  EXPECT_LE(t.back(), 9.7);
  const auto s = nice_ticks(-0.012, 0.013, 5);
  EXPECT_NEAR(s[1] - s[0], 0.005, 1e-12);
  EXPECT_EQ(std::count(s.begin(), s.end(), 0.0), 1);
}

TEST(EvalPlot, RendersSeriesInTheirColours) {
  PlotSeries a{"a", {0, 1, 2}, {0, 1, 0}, palette_color(0)};
  PlotSeries b{"b", {0, 1, 2}, {1, 0, 1}, palette_color(1)};
  PlotOptions o;
  o.title = "test";
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  const cv::Mat img = render_line_plot({a, b}, o);
  ASSERT_EQ(img.cols, o.width);
  ASSERT_EQ(img.rows, o.height);
  auto count_colour = [&](const cv::Scalar& c) {
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const auto p = img.at<cv::Vec3b>(y, x);
        n += (p[0] == c[0] && p[1] == c[1] && p[2] == c[2]) ? 1 : 0;
      }
    return n;
  };
  EXPECT_GT(count_colour(palette_color(0)), 200);
  EXPECT_GT(count_colour(palette_color(1)), 200);
  EXPECT_GT(count_colour(cv::Scalar(30, 30, 30)), 100);  // text and ticks
}

// The match-eval figure: priors above, the per-pair rates below as dots on a fixed [0, 1] axis
// (a pair without priors has none), the two panels stacked.
TEST(EvalPlot, MatchEvalPairsStacksCountsOverRates) {
  MatchEvalPairs m;
  m.title = "test";
  m.t_s = {0, 1, 2, 3};
  m.priors = {0, 40, 80, 0};
  m.seeds = {5, 5, 0, 20};
  m.inlier_rate = {NAN, 1.0, 0.9, NAN};
  const cv::Mat img = plot_match_eval_pairs(m);
  ASSERT_EQ(img.cols, 1000);
  ASSERT_EQ(img.rows, 480 + 320);
  auto count_in = [&](const cv::Rect& r, const cv::Scalar& c) {
    int n = 0;
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) {
        const auto p = img.at<cv::Vec3b>(y, x);
        n += (p[0] == c[0] && p[1] == c[1] && p[2] == c[2]) ? 1 : 0;
      }
    return n;
  };
  const cv::Rect top(0, 0, 1000, 480), bottom(0, 480, 1000, 320);
  EXPECT_GT(count_in(top, palette_color(0)), 200);     // the priors' line
  EXPECT_EQ(count_in(bottom, palette_color(0)), 0);
  EXPECT_GT(count_in(bottom, palette_color(2)), 10);   // two rate dots and the legend's
  EXPECT_LT(count_in(bottom, palette_color(2)), 200);  // dots, not a line
  // The rate axis is fixed at [0, 1]: the dot at 0.9 (t = 2, right of the legend) sits near the
  // panel's top, where a data-fitted axis (0.9 to 1.0) would put it at the bottom.
  int lowest = -1;
  const cv::Scalar c = palette_color(2);
  for (int y = bottom.y; y < bottom.y + bottom.height; ++y)
    for (int x = 560; x < img.cols; ++x) {
      const auto p = img.at<cv::Vec3b>(y, x);
      if (p[0] == c[0] && p[1] == c[1] && p[2] == c[2]) lowest = y;
    }
  ASSERT_GE(lowest, 0);
  EXPECT_LT(lowest - bottom.y, 100) << lowest;
  m.seeds.pop_back();
  EXPECT_THROW(plot_match_eval_pairs(m), Error);
}

TEST(EvalPlot, ReportDrawsTrajectoryAndErrorFigures) {
  const std::string root = vti::test::temp_dir("eval_plot_tree");
  const std::string gt = test::write_temp_tum(root, "gt.tum", test::helix(200));
  int k = 0;
  for (const std::string cfg : {"stereo-rgb", "cross"}) {
    const fs::path dir = fs::path(root) / "results" / cfg / "DAY-OUT";
    fs::create_directories(dir);
    Trajectory est = test::helix(200);
    for (auto& p : est) p.T_w_b.translation() *= 1.0 + 0.02 * (k + 1);
    test::write_temp_tum(dir.string(), "trajectory.tum", est);
    config::write_json_file((dir / "status.json").string(), {{"status", "ok"}});
    evaluate_run(dir.string(), gt);
    ++k;
  }
  const std::string out = vti::test::temp_dir("eval_plot_out");
  const ReportSummary s = write_report(root + "/results", out, {});
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  for (const char* f : {"plots/DAY-OUT_trajectories.png", "plots/DAY-OUT_ate_trans.png"}) {
    const cv::Mat img = cv::imread(out + "/" + f);
    ASSERT_FALSE(img.empty()) << f;
    EXPECT_GT(img.cols, 500);
  }
}

}  // namespace vti::eval
