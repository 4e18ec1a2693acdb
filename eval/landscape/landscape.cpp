#include "eval/landscape/landscape.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/pattern.hpp"
#include "core/srw/srw.hpp"

namespace vti::landscape {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// z-scored [0,1] image: removes gain and offset, puts both modalities on one scale.
cv::Mat normalise(const cv::Mat& unit) {
  cv::Scalar mean, sd;
  cv::meanStdDev(unit, mean, sd);
  cv::Mat out;
  unit.convertTo(out, CV_32F, 1.0 / std::max(sd[0], 1e-12), -mean[0] / std::max(sd[0], 1e-12));
  return out;
}

float bilinear(const cv::Mat& img, double u, double v) {
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  const float a = static_cast<float>(u - x0), b = static_cast<float>(v - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (1 - b) * ((1 - a) * r0[x0] + a * r0[x0 + 1]) + b * ((1 - a) * r1[x0] + a * r1[x0 + 1]);
}

double huber(double r, double k) {
  const double a = std::abs(r);
  return a <= k ? 0.5 * r * r : k * (a - 0.5 * k);
}

struct Point {
  int u, v;
  double depth;
};

std::vector<Point> select_points(const ModalityView& view, const LandscapeOptions& opt) {
  const Modality modality = view.bit_depth > 8 ? Modality::kThermal : Modality::kRgb;
  const cv::Mat intensity = photometric::to_intensity(view.host_raw, modality, view.bit_depth, opt.intensity);
  const auto pyramid = photometric::ImagePyramid::build(intensity);
  std::vector<Point> pts;
  for (const auto& s : photometric::select_pixels(pyramid, opt.selector, photometric::kPatternRadius + 2)) {
    const float d = view.host_depth.at<float>(s.y, s.x);
    if (d > 0.f && std::isfinite(d)) pts.push_back({s.x, s.y, d});
  }
  return pts;
}

}  // namespace

std::vector<double> yaw_offsets(const LandscapeOptions& o) {
  require(o.steps >= 2, "landscape needs at least 2 steps", {"", 0, "steps"});
  std::vector<double> out(o.steps);
  for (int k = 0; k < o.steps; ++k) out[k] = -o.yaw_range_deg + 2.0 * o.yaw_range_deg * k / (o.steps - 1);
  return out;
}

SE3 perturb_yaw(const SE3& T_w_b, double yaw_rad) {
  const Quat dq(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
  return SE3(dq * T_w_b.so3(), T_w_b.translation());
}

ViewEnergies evaluate_view(const ModalityView& view, const SE3& T_w_bh, const SE3& T_w_bt,
                           const std::vector<double>& yaw_rad, const LandscapeOptions& opt) {
  require(!view.host_raw.empty() && !view.target_raw.empty(), "landscape: empty image");
  require(view.host_depth.type() == CV_32F && view.host_depth.size() == view.host_raw.size(),
          "landscape: host depth must be CV_32F with the image's size");
  const cv::Mat host_unit = srw::to_unit(view.host_raw, view.bit_depth);
  const cv::Mat host = normalise(host_unit);
  const cv::Mat target = normalise(srw::to_unit(view.target_raw, view.bit_depth));
  const srw::SrwMap weights = srw::compute_srw_unit(host_unit, view.bit_depth, opt.srw);
  const std::vector<Point> pts = select_points(view, opt);
  const SE3 T_w_ch = T_w_bh * view.T_b_c;
  std::vector<SE3> T_ct_ch;
  for (double y : yaw_rad) T_ct_ch.push_back((perturb_yaw(T_w_bt, y) * view.T_b_c).inverse() * T_w_ch);

  ViewEnergies out;
  out.hnr = weights.hnr;
  out.energies.assign(yaw_rad.size(), {});
  const double border = 1.0;
  std::vector<double> e(yaw_rad.size());
  for (const Point& p : pts) {
    bool valid = true;
    for (size_t k = 0; k < yaw_rad.size() && valid; ++k) {
      double sum = 0;
      for (const auto& off : photometric::kPattern) {
        const int hu = p.u + off[0], hv = p.v + off[1];
        Vec3 ray;
        if (!view.camera.unproject(Vec2(hu, hv), &ray)) {
          valid = false;
          break;
        }
        Vec2 uv;
        if (!view.camera.project(T_ct_ch[k] * (ray * p.depth), &uv) ||
            uv.x() < border || uv.y() < border || uv.x() > target.cols - 2 - border ||
            uv.y() > target.rows - 2 - border) {
          valid = false;
          break;
        }
        sum += huber(bilinear(target, uv.x(), uv.y()) - host.at<float>(hv, hu), opt.huber);
      }
      e[k] = sum / photometric::kPatternSize;
    }
    if (!valid) continue;
    for (size_t k = 0; k < e.size(); ++k) out.energies[k].push_back(e[k]);
    out.srw_weights.push_back(weights.srw.at<float>(p.v, p.u));
  }
  return out;
}

Curves sweep(const std::vector<PairInput>& pairs, const LandscapeOptions& opt) {
  require(!pairs.empty(), "landscape: no frame pairs");
  Curves c;
  c.yaw_deg = yaw_offsets(opt);
  // Sized up front: GCC 12 at -O3 warns on the push_back version (-Wfree-nonheap-object, a false
  // positive).
  std::vector<double> yaw_rad(c.yaw_deg.size());
  for (size_t k = 0; k < yaw_rad.size(); ++k) yaw_rad[k] = c.yaw_deg[k] * kDegToRad;
  const size_t K = yaw_rad.size();
  std::vector<double> rgb_sum(K, 0), tir_sum(K, 0), rgb_wsum(K, 0), tir_wsum(K, 0);
  for (const PairInput& pair : pairs) {
    const ViewEnergies r = evaluate_view(pair.rgb, pair.T_w_bh, pair.T_w_bt, yaw_rad, opt);
    const ViewEnergies t = evaluate_view(pair.tir, pair.T_w_bh, pair.T_w_bt, yaw_rad, opt);
    c.rgb_points += static_cast<int>(r.srw_weights.size());
    c.tir_points += static_cast<int>(t.srw_weights.size());
    for (double w : r.srw_weights) c.rgb_weight += w;
    for (double w : t.srw_weights) c.tir_weight += w;
    for (size_t k = 0; k < K; ++k) {
      for (size_t i = 0; i < r.srw_weights.size(); ++i) {
        rgb_sum[k] += r.energies[k][i];
        rgb_wsum[k] += r.srw_weights[i] * r.energies[k][i];
      }
      for (size_t i = 0; i < t.srw_weights.size(); ++i) {
        tir_sum[k] += t.energies[k][i];
        tir_wsum[k] += t.srw_weights[i] * t.energies[k][i];
      }
    }
  }
  require(c.rgb_points + c.tir_points > 0, "landscape: no point survived selection and the sweep");
  auto ratio = [](double a, double b) { return b > 0 ? a / b : std::nan(""); };
  for (size_t k = 0; k < K; ++k) {
    c.rgb.push_back(ratio(rgb_sum[k], c.rgb_points));
    c.tir.push_back(ratio(tir_sum[k], c.tir_points));
    c.naive.push_back(ratio(rgb_sum[k] + tir_sum[k], c.rgb_points + c.tir_points));
    c.srw.push_back(ratio(rgb_wsum[k] + tir_wsum[k], c.rgb_weight + c.tir_weight));
  }
  return c;
}

CurveStats analyse_curve(const std::vector<double>& x, const std::vector<double>& y) {
  require(x.size() == y.size() && x.size() >= 3, "analyse_curve: need >= 3 samples");
  CurveStats s;
  size_t k = 0;
  bool any = false;
  for (size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) continue;
    if (!any || y[i] < y[k]) k = i;
    if (!any || y[i] > s.max) s.max = y[i];
    any = true;
  }
  if (!any) {
    s.argmin_deg = s.curvature = s.half_width_deg = std::nan("");
    s.bounded = false;
    return s;
  }
  s.min = y[k];
  s.argmin_deg = x[k];
  s.depth = s.max > 0 ? (s.max - s.min) / s.max : 0.0;
  const double scale = s.max > 0 ? 1.0 / s.max : 1.0;  // curvature of the max-normalised curve
  // Three samples centred on the minimum; one-sided at the ends of the sweep.
  const size_t mid = std::clamp<size_t>(k, 1, y.size() - 2), lo = mid - 1, hi = mid + 1;
  const double h = x[mid] - x[lo];
  s.curvature = scale * (y[lo] - 2 * y[mid] + y[hi]) / (h * h);
  // Width at half height between the minimum and the maximum, crossings linearly interpolated.
  const double level = s.min + 0.5 * (s.max - s.min);
  double left = x.front(), right = x.back();
  bool lb = false, rb = false;
  for (size_t i = k; i > 0; --i)
    if (y[i - 1] >= level) {
      left = x[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (x[i] - x[i - 1]);
      lb = true;
      break;
    }
  for (size_t i = k; i + 1 < y.size(); ++i)
    if (y[i + 1] >= level) {
      right = x[i] + (level - y[i]) / (y[i + 1] - y[i]) * (x[i + 1] - x[i]);
      rb = true;
      break;
    }
  s.half_width_deg = right - left;
  s.bounded = lb && rb;
  return s;
}

}  // namespace vti::landscape
