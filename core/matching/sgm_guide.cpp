#include "core/matching/sgm_guide.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::matching {

namespace {

cv::Mat erode_ok(const cv::Mat& ok, int radius) {
  if (ok.empty()) return ok;
  cv::Mat m;
  const int k = 2 * radius + 1;
  cv::erode(ok, m, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
            cv::Scalar(0));
  return m;
}

// All normalised descriptors of an image (row-major, n floats each); `has` marks valid ones.
struct DescImage {
  DescImage(const cv::Mat& img, const cv::Mat& content, DescriptorKind kind, float eps, float coarse_weight)
      : d(img, kind, eps, coarse_weight), n(d.size()) {
    // A window must lie wholly on image content (the fill's border is an edge of neither scene).
    const cv::Mat ok = erode_ok(content, d.radius() + 1);
    W = img.cols;
    H = img.rows;
    v.assign(static_cast<size_t>(W) * H * n, 0.f);
    has.assign(static_cast<size_t>(W) * H, 0);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (!d.valid(x, y) || (!ok.empty() && !ok.at<uint8_t>(y, x))) continue;
        if (d.extract(x, y, &v[(static_cast<size_t>(y) * W + x) * n]) > 0) has[static_cast<size_t>(y) * W + x] = 1;
      }
  }
  const float* at(int x, int y) const { return &v[(static_cast<size_t>(y) * W + x) * n]; }
  bool ok(int x, int y) const { return has[static_cast<size_t>(y) * W + x] != 0; }
  DenseDescriptor d;
  int n, W = 0, H = 0;
  std::vector<float> v;
  std::vector<char> has;
};

// Winner and a uniqueness-passing flag over one aggregated cost row of nd values.
bool winner(const float* s, int nd, double uniqueness, int* best, double* sub) {
  int b = 0;
  for (int i = 1; i < nd; ++i)
    if (s[i] < s[b]) b = i;
  float second = std::numeric_limits<float>::infinity();
  for (int i = 0; i < nd; ++i)
    if (std::abs(i - b) >= 2) second = std::min(second, s[i]);
  *best = b;
  *sub = 0;
  if (b > 0 && b < nd - 1) {
    const double den = s[b - 1] - 2.0 * s[b] + s[b + 1];
    if (den > 1e-9) *sub = std::clamp(0.5 * (s[b - 1] - s[b + 1]) / den, -0.5, 0.5);
  }
  return second >= uniqueness * std::max(s[b], 1e-6f);
}

}  // namespace

cv::Mat sgm_disparity(const cv::Mat& left, const cv::Mat& right, const cv::Mat& ok_left, const cv::Mat& ok_right,
                      DescriptorKind kind, int d_min, int d_max, const SgmGuideOptions& o, float ngf_eps,
                      float coarse_weight) {
  require(left.type() == CV_8UC1 && right.type() == CV_8UC1 && left.size() == right.size(),
          "sgm_disparity expects two CV_8UC1 images of one size");
  require(d_max > d_min, "sgm_disparity: empty disparity range");
  const int W = left.cols, H = left.rows, nd = d_max - d_min + 1;
  const DescImage L(left, ok_left, kind, ngf_eps, coarse_weight), R(right, ok_right, kind, ngf_eps, coarse_weight);
  const int n = L.n;
  // Matching cost C(x, y, d) = 1 - cosine; 1 (uninformative) where either side has none.
  std::vector<float> C(static_cast<size_t>(W) * H * nd, 1.f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!L.ok(x, y)) continue;
      float* c = &C[(static_cast<size_t>(y) * W + x) * nd];
      const float* a = L.at(x, y);
      for (int k = 0; k < nd; ++k) {
        const int xr = x - (d_min + k);
        if (xr < 0 || xr >= W || !R.ok(xr, y)) continue;
        const float* b = R.at(xr, y);
        float s = 0;
        for (int i = 0; i < n; ++i) s += a[i] * b[i];
        c[k] = 1.f - s;
      }
    }
  // Aggregate along 4 paths into S.
  std::vector<float> S(C.size(), 0.f), prev(nd), cur(nd);
  const float P1 = static_cast<float>(o.p1), P2 = static_cast<float>(o.p2);
  auto path = [&](int x0, int y0, int dx, int dy, int len) {
    float prev_min = 0;
    for (int t = 0; t < len; ++t) {
      const int x = x0 + t * dx, y = y0 + t * dy;
      const float* c = &C[(static_cast<size_t>(y) * W + x) * nd];
      float* s = &S[(static_cast<size_t>(y) * W + x) * nd];
      float cur_min = std::numeric_limits<float>::infinity();
      for (int k = 0; k < nd; ++k) {
        float v = c[k];
        if (t > 0) {
          float m = std::min(prev[k], prev_min + P2);
          if (k > 0) m = std::min(m, prev[k - 1] + P1);
          if (k < nd - 1) m = std::min(m, prev[k + 1] + P1);
          v += m - prev_min;
        }
        cur[k] = v;
        s[k] += v;
        cur_min = std::min(cur_min, v);
      }
      prev.swap(cur);
      prev_min = cur_min;
    }
  };
  for (int y = 0; y < H; ++y) {
    path(0, y, 1, 0, W);
    path(W - 1, y, -1, 0, W);
  }
  for (int x = 0; x < W; ++x) {
    path(x, 0, 0, 1, H);
    path(x, H - 1, 0, -1, H);
  }
  cv::Mat disp(H, W, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  cv::Mat right_best(H, W, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  if (o.lr_tolerance > 0) {
    // Right-image winners from the same aggregated volume: pixel xr's costs are S(xr + d, d).
    std::vector<float> col(nd);
    for (int y = 0; y < H; ++y)
      for (int xr = 0; xr < W; ++xr) {
        if (!R.ok(xr, y)) continue;
        bool any = false;
        for (int k = 0; k < nd; ++k) {
          const int x = xr + d_min + k;
          col[k] = x >= 0 && x < W && L.ok(x, y) ? S[(static_cast<size_t>(y) * W + x) * nd + k]
                                                   : std::numeric_limits<float>::infinity();
          any |= std::isfinite(col[k]);
        }
        if (!any) continue;
        int b;
        double sub;
        winner(col.data(), nd, 1.0, &b, &sub);
        right_best.at<float>(y, xr) = static_cast<float>(d_min + b);
      }
  }
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!L.ok(x, y)) continue;
      int b;
      double sub;
      if (!winner(&S[(static_cast<size_t>(y) * W + x) * nd], nd, o.uniqueness, &b, &sub)) continue;
      if (b == 0 || b == nd - 1) continue;
      const double d = d_min + b + sub;
      if (o.lr_tolerance > 0) {
        const int xr = static_cast<int>(std::lround(x - d));
        if (xr < 0 || xr >= W) continue;
        const float db = right_best.at<float>(y, xr);
        if (!std::isfinite(db) || std::abs(db - d) > o.lr_tolerance) continue;
      }
      disp.at<float>(y, x) = static_cast<float>(d);
    }
  return disp;
}

}  // namespace vti::matching
