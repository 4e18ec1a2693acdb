#include "eval/landscape/landscape_output.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>

#include "core/common/error.hpp"

namespace vti::landscape {

const std::vector<std::string>& curve_names() {
  static const std::vector<std::string> names{"rgb", "tir", "naive", "srw"};
  return names;
}

const std::vector<double>& curve(const Curves& c, const std::string& name) {
  if (name == "rgb") return c.rgb;
  if (name == "tir") return c.tir;
  if (name == "naive") return c.naive;
  if (name == "srw") return c.srw;
  throw Error("unknown landscape curve '" + name + "'");
}

namespace {
std::vector<double> normalised(const std::vector<double>& v) {
  double m = 0;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, x);
  std::vector<double> out;
  for (double x : v) out.push_back(m > 0 ? x / m : x);
  return out;
}
}  // namespace

void write_csv(const std::string& path, const Curves& c) {
  std::ofstream f(path);
  require(f.good(), "cannot write", {path, 0, ""});
  f << "yaw_deg,rgb,tir,naive,srw\n";
  std::vector<std::vector<double>> cols;
  for (const auto& n : curve_names()) cols.push_back(normalised(curve(c, n)));
  char buf[64];
  for (size_t k = 0; k < c.yaw_deg.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f", c.yaw_deg[k]);
    f << buf;
    for (const auto& col : cols) {
      std::snprintf(buf, sizeof buf, ",%.8f", col[k]);
      f << buf;
    }
    f << "\n";
  }
  require(f.good(), "write failed", {path, 0, ""});
}

nlohmann::json stats_json(const Curves& c) {
  nlohmann::json j;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (const auto& n : curve_names()) {
    const CurveStats s = analyse_curve(c.yaw_deg, curve(c, n));
    j["curves"][n] = {{"argmin_deg", num(s.argmin_deg)}, {"curvature", num(s.curvature)},
                      {"half_width_deg", num(s.half_width_deg)}, {"depth", num(s.depth)}, {"bounded", s.bounded},
                      {"min", num(s.min)}, {"max", num(s.max)}};
  }
  j["points"] = {{"rgb", c.rgb_points}, {"tir", c.tir_points}};
  j["srw_weight_sum"] = {{"rgb", c.rgb_weight}, {"tir", c.tir_weight}};
  j["definitions"] = {
      {"curvature", "second difference at the minimum of the max-normalised curve, 1/deg^2"},
      {"half_width_deg", "full width of the basin at half height between its minimum and maximum, deg"},
      {"depth", "(max - min) / max of the curve"},
      {"energy", "weighted mean over points of the mean Huber residual of the DSO 8-pixel pattern, "
                 "z-scored intensities"}};
  return j;
}

cv::Mat render_plot(const Curves& c, const std::string& title) {
  const int W = 900, H = 560, L = 90, R = 200, T = 60, B = 70;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double x0 = c.yaw_deg.front(), x1 = c.yaw_deg.back();
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - y * (H - T - B); };  // y in [0, 1]
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and ticks.
  for (int i = 0; i <= 10; ++i) {
    const double y = i / 10.0;
    cv::line(img, cv::Point(L, py(y)), cv::Point(W - R, py(y)), cv::Scalar(230, 230, 230), 1);
    if (i % 2 == 0)
      cv::putText(img, cv::format("%.1f", y), cv::Point(L - 45, py(y) + 5), font, 0.45, cv::Scalar(0, 0, 0), 1,
                  cv::LINE_AA);
  }
  for (int i = 0; i <= 10; ++i) {
    const double x = x0 + (x1 - x0) * i / 10.0;
    cv::line(img, cv::Point(px(x), T), cv::Point(px(x), H - B), cv::Scalar(230, 230, 230), 1);
    cv::putText(img, cv::format("%.1f", x), cv::Point(px(x) - 15, H - B + 20), font, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, cv::Point(L, T), cv::Point(W - R, H - B), cv::Scalar(0, 0, 0), 1);
  cv::putText(img, "yaw perturbation [deg]", cv::Point(L + (W - L - R) / 2 - 95, H - 20), font, 0.55,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "normalised photometric error", cv::Point(10, T - 15), font, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, title, cv::Point(L + 150, 30), font, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const std::vector<cv::Scalar> colours{cv::Scalar(40, 160, 40), cv::Scalar(30, 30, 220), cv::Scalar(200, 120, 30),
                                        cv::Scalar(20, 20, 20)};
  const std::vector<std::string> labels{"RGB only", "TIR only", "RGB+TIR naive", "RGB+TIR SRW"};
  for (size_t n = 0; n < curve_names().size(); ++n) {
    const std::vector<double> y = normalised(curve(c, curve_names()[n]));
    std::vector<cv::Point> pts;
    for (size_t k = 0; k < y.size(); ++k)
      if (std::isfinite(y[k])) pts.emplace_back(cvRound(px(c.yaw_deg[k])), cvRound(py(y[k])));
    if (pts.size() >= 2)
      cv::polylines(img, pts, false, colours[n], n == 3 ? 3 : 2, cv::LINE_AA);
    const CurveStats s = analyse_curve(c.yaw_deg, curve(c, curve_names()[n]));
    const int ly = T + 20 + static_cast<int>(n) * 48;
    cv::line(img, cv::Point(W - R + 15, ly), cv::Point(W - R + 45, ly), colours[n], 3, cv::LINE_AA);
    cv::putText(img, labels[n], cv::Point(W - R + 52, ly + 5), font, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, cv::format("min %.2f, w %.2f", s.argmin_deg, s.half_width_deg), cv::Point(W - R + 52, ly + 22),
                font, 0.38, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  }
  cv::line(img, cv::Point(px(0), T), cv::Point(px(0), H - B), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  return img;
}

}  // namespace vti::landscape
