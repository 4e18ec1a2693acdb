#include "eval/figures.hpp"

#include "eval/plot.hpp"

#include <cmath>
#include <cstdio>

#include "core/common/error.hpp"

namespace vti::eval {

cv::Mat plot_top_view(const std::string& title, const TrajectoryData& gt, const std::vector<MethodTrack>& methods) {
  std::vector<PlotSeries> series;
  PlotSeries g;
  g.label = "ground truth";
  g.color = cv::Scalar(0, 0, 0);
  g.dashed = true;
  g.mark_start = true;
  for (const auto& p : gt.poses) {
    g.x.push_back(p.t.x());
    g.y.push_back(p.t.y());
  }
  series.push_back(g);
  for (size_t i = 0; i < methods.size(); ++i) {
    PlotSeries s;
    s.label = methods[i].label;
    s.color = palette_color(i);
    for (const auto& p : methods[i].result->est_aligned.poses) {
      s.x.push_back(p.t.x());
      s.y.push_back(p.t.y());
    }
    series.push_back(s);
  }
  PlotOptions o;
  o.title = title;
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  o.equal_aspect = true;
  return render_line_plot(series, o);
}

cv::Mat plot_error_over_time(const std::string& title, const TrajectoryData& gt,
                             const std::vector<MethodTrack>& methods) {
  const double t0 = gt.empty() ? 0.0 : gt.t_s.front();
  std::vector<PlotSeries> series;
  for (size_t i = 0; i < methods.size(); ++i) {
    const EvalResult& r = *methods[i].result;
    PlotSeries s;
    s.label = methods[i].label;
    s.color = palette_color(i);
    for (size_t k = 0; k < r.ate_trans_errors.size() && k < r.gt_matched.size(); ++k) {
      s.x.push_back(r.gt_matched.t_s[k] - t0);
      s.y.push_back(r.ate_trans_errors[k]);
    }
    series.push_back(s);
  }
  PlotOptions o;
  o.title = title;
  o.x_label = "time [s]";
  o.y_label = "translation error [m]";
  o.height = 560;
  return render_line_plot(series, o);
}

cv::Mat plot_match_eval_pairs(const MatchEvalPairs& pairs) {
  const size_t n = pairs.t_s.size();
  require(pairs.priors.size() == n && pairs.seeds.size() == n && pairs.inlier_rate.size() == n,
          "plot_match_eval_pairs: one value per pair in every series");
  PlotSeries priors, seeds;
  priors.label = "priors";
  priors.color = palette_color(0);
  seeds.label = "seeds (failed a triangulation gate)";
  seeds.color = cv::Scalar(128, 128, 128);
  seeds.dashed = true;
  priors.x = seeds.x = pairs.t_s;
  priors.y = pairs.priors;
  seeds.y = pairs.seeds;
  PlotOptions top;
  top.title = pairs.title;
  top.x_label = "time [s]";
  top.y_label = "per keyframe pair";
  top.height = 480;
  PlotSeries rate, target;
  rate.label = "prior inlier rate (each pair with priors)";
  rate.color = palette_color(2);
  rate.markers = true;
  rate.thickness = 1;
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(pairs.inlier_rate[i])) {
      rate.x.push_back(pairs.t_s[i]);
      rate.y.push_back(pairs.inlier_rate[i]);
    }
  char target_label[48];
  std::snprintf(target_label, sizeof target_label, "target %.2f", pairs.target_rate);
  target.label = target_label;
  target.color = cv::Scalar(0, 0, 0);
  target.dashed = true;
  target.thickness = 1;
  const double t0 = n ? pairs.t_s.front() : 0.0, t1 = n ? pairs.t_s.back() : 1.0;
  target.x = {t0, t1};
  target.y = {pairs.target_rate, pairs.target_rate};
  PlotOptions bottom = top;
  bottom.title.clear();
  bottom.y_label = "inlier rate";
  bottom.height = 320;
  bottom.y_lo = 0.0;
  bottom.y_hi = 1.0;
  bottom.legend_bottom_left = true;  // the rates gather near 1
  cv::Mat out;
  cv::vconcat(render_line_plot({priors, seeds}, top), render_line_plot({target, rate}, bottom), out);
  return out;
}

}  // namespace vti::eval
