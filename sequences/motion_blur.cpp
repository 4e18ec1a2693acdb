#include "sequences/motion_blur.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::sequences {

namespace {
constexpr double kStillPx = 0.3;   // below this path length a pixel keeps its stamp value
constexpr double kTapPx = 0.7;     // tap spacing along the path
constexpr int kMaxTaps = 48;

template <int C>
inline void bilinear(const cv::Mat& img, double x, double y, float* out) {
  x = std::clamp(x, 0.0, img.cols - 1.0), y = std::clamp(y, 0.0, img.rows - 1.0);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* a = img.ptr<float>(y0) + C * x0;
  const float* b = img.ptr<float>(y0) + C * x1;
  const float* c = img.ptr<float>(y1) + C * x0;
  const float* d = img.ptr<float>(y1) + C * x1;
  for (int k = 0; k < C; ++k)
    out[k] = (1 - fy) * ((1 - fx) * a[k] + fx * b[k]) + fy * ((1 - fx) * c[k] + fx * d[k]);
}
}  // namespace

TimeKernel TimeKernel::box(double exposure_s) {
  TimeKernel k;
  k.kind = Kind::kBox;
  k.t_begin = -0.5 * exposure_s;
  k.t_end = 0.5 * exposure_s;
  return k;
}

TimeKernel TimeKernel::exponential(double tau_s) {
  TimeKernel k;
  k.kind = Kind::kExponential;
  k.tau = tau_s;
  k.t_begin = -4.0 * tau_s;  // 98 % of the response
  k.t_end = 0.0;
  return k;
}

double TimeKernel::weight(double t) const {
  if (t < t_begin || t > t_end) return 0.0;
  return kind == Kind::kBox ? 1.0 : std::exp((t - t_end) / tau);
}

double TimeKernel::centroid() const {
  if (kind == Kind::kBox) return 0.5 * (t_begin + t_end);
  // Mean of s under the weight exp(s / tau) on [s0, 0], s0 = t_begin - t_end, in closed form.
  const double s0 = t_begin - t_end, e = std::exp(s0 / tau);
  const double mean = (-tau * (1 - e) - s0 * e) / (1 - e);  // int s e^{s/tau} ds / int e^{s/tau} ds
  return t_end + mean;
}

std::vector<double> MotionBlur::knot_times(const TimeKernel& k) {
  std::vector<double> t(kKnots);
  for (int i = 0; i < kKnots; ++i) t[i] = k.t_begin + (k.t_end - k.t_begin) * i / (kKnots - 1);
  return t;
}

MotionBlur::MotionBlur(const CameraCalibration& cam) : model_(cam.model) {
  const int w = model_.width, h = model_.height;
  rx_.resize(static_cast<size_t>(w) * h);
  ry_.resize(rx_.size());
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      Vec3 ray;
      if (!model_.unproject(Vec2(u, v), &ray)) throw Error("unproject failed for camera " + cam.label);
      rx_[static_cast<size_t>(v) * w + u] = static_cast<float>(ray.x() / ray.z());
      ry_[static_cast<size_t>(v) * w + u] = static_cast<float>(ray.y() / ray.z());
    }
}

void MotionBlur::apply(const cv::Mat& radiance, const cv::Mat& depth, const std::vector<SE3>& T_c_ck,
                       const TimeKernel& kernel, cv::Mat* out, BlurStats* stats) const {
  require(static_cast<int>(T_c_ck.size()) == kKnots, "motion blur needs one pose per knot");
  const int w = radiance.cols, h = radiance.rows, ch = radiance.channels();
  out->create(h, w, radiance.type());
  std::vector<Mat3> R(kKnots);
  std::vector<Vec3> t(kKnots);
  for (int i = 0; i < kKnots; ++i) R[i] = T_c_ck[i].rotation(), t[i] = T_c_ck[i].translation();
  const std::vector<double> tk = knot_times(kernel);
  std::vector<float> path(static_cast<size_t>(w) * h, 0.f);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    Vec2 g[kKnots];
    for (int v = rows.start; v < rows.end; ++v) {
      const float* z = depth.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const size_t i = static_cast<size_t>(v) * w + u;
        const Vec3 ray(rx_[i], ry_[i], 1.0);
        double len = 0;
        for (int k = 0; k < kKnots; ++k) {
          // The sky is at infinity: only the rotation moves it.
          const Vec3 X = z[u] > 0 ? Vec3(R[k] * (z[u] * ray) + t[k]) : Vec3(R[k] * ray);
          if (X.z() <= 1e-3 || !model_.project(X, &g[k])) g[k] = Vec2(u, v);
          if (k > 0) len += (g[k] - g[k - 1]).norm();
        }
        path[i] = static_cast<float>(len);
        float* o = out->ptr<float>(v) + ch * u;
        if (len < kStillPx || kernel.empty()) {
          const float* s = radiance.ptr<float>(v) + ch * u;
          for (int c = 0; c < ch; ++c) o[c] = s[c];
          continue;
        }
        const int n = std::clamp(static_cast<int>(std::ceil(len / kTapPx)) + 1, 2, kMaxTaps);
        float acc[3] = {0, 0, 0}, px[3];
        double wsum = 0;
        for (int j = 0; j < n; ++j) {
          const double tt = kernel.t_begin + (j + 0.5) / n * (kernel.t_end - kernel.t_begin);
          const double x = (tt - tk[0]) / (tk[kKnots - 1] - tk[0]) * (kKnots - 1);
          const int k0 = std::clamp(static_cast<int>(x), 0, kKnots - 2);
          const double f = x - k0;
          const Vec2 p = (1 - f) * g[k0] + f * g[k0 + 1];
          const double wt = kernel.weight(tt);
          if (ch == 3) bilinear<3>(radiance, p.x(), p.y(), px);
          else bilinear<1>(radiance, p.x(), p.y(), px);
          for (int c = 0; c < ch; ++c) acc[c] += static_cast<float>(wt) * px[c];
          wsum += wt;
        }
        for (int c = 0; c < ch; ++c) o[c] = static_cast<float>(acc[c] / wsum);
      }
    }
  });
  if (stats) {
    std::vector<float> sub;
    sub.reserve(path.size() / 16 + 1);
    double sum = 0;
    for (size_t i = 0; i < path.size(); i += 16) sub.push_back(path[i]), sum += path[i];
    std::nth_element(sub.begin(), sub.begin() + sub.size() / 2, sub.end());
    stats->median_path_px = sub.empty() ? 0.0 : sub[sub.size() / 2];
    stats->mean_path_px = sub.empty() ? 0.0 : sum / sub.size();
  }
}

}  // namespace vti::sequences
