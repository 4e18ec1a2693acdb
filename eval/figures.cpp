#include "eval/figures.hpp"

#include "eval/plot.hpp"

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

}  // namespace vti::eval
