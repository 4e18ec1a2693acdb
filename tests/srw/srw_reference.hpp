#pragma once
// Straightforward (slow, loop-based, double precision) reference implementations of the SRW
// parts, written from the definitions and independent of the optimised code paths.
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace vti::srw::ref {

inline double px(const cv::Mat& u, int y, int x) {
  return u.at<float>(std::clamp(y, 0, u.rows - 1), std::clamp(x, 0, u.cols - 1));
}

inline cv::Mat sobel(const cv::Mat& u) {
  static const int kx[3][3] = {{-1, 0, 1}, {-2, 0, 2}, {-1, 0, 1}};
  cv::Mat out(u.size(), CV_64F);
  for (int y = 0; y < u.rows; ++y)
    for (int x = 0; x < u.cols; ++x) {
      double gx = 0, gy = 0;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          gx += kx[j + 1][i + 1] * px(u, y + j, x + i);
          gy += kx[i + 1][j + 1] * px(u, y + j, x + i);  // transposed kernel
        }
      out.at<double>(y, x) = std::sqrt(gx * gx + gy * gy);
    }
  return out;
}

inline int quant(double v, int levels, double phase) {
  v = std::clamp(v, 0.0, 1.0);
  return std::clamp(static_cast<int>(std::floor(v * (levels - 1) + 0.5 - phase)), 0, levels - 1);
}

inline cv::Mat entropy(const cv::Mat& u, int patch, int levels, bool two_phase) {
  const int r = patch / 2;
  cv::Mat out(u.size(), CV_64F);
  for (int y = 0; y < u.rows; ++y)
    for (int x = 0; x < u.cols; ++x) {
      double best = 1e9;
      for (double phase : {0.0, 0.5}) {
        if (phase > 0 && !two_phase) break;
        std::map<int, int> hist;
        for (int j = -r; j <= r; ++j)
          for (int i = -r; i <= r; ++i) ++hist[quant(px(u, y + j, x + i), levels, phase)];
        double h = 0;
        for (const auto& [bin, c] : hist) {
          const double p = static_cast<double>(c) / (patch * patch);
          h -= p * std::log2(p);
        }
        best = std::min(best, h);
      }
      out.at<double>(y, x) = best;
    }
  return out;
}

inline cv::Mat xi(const cv::Mat& g, const cv::Mat& h, double ratio, double tau) {
  const double mean_g = cv::mean(g)[0];
  cv::Mat out(g.size(), CV_64F);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x) {
      const double G = g.at<double>(y, x);
      const double kept = G >= ratio * mean_g ? G : 0.0;
      const double pen = h.at<double>(y, x) <= tau ? mean_g : 0.0;
      out.at<double>(y, x) = std::max(kept - pen, 0.0);
    }
  return out;
}

struct Energies {
  double e_low, e_high;
};

/// Full multi-level orthonormal Haar with every band materialised.
inline Energies haar(const cv::Mat& u, int levels) {
  const int b = 1 << levels;
  int w = u.cols / b * b, h = u.rows / b * b;
  std::vector<std::vector<double>> a(h, std::vector<double>(w));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) a[y][x] = u.at<float>(y, x);
  Energies e{0, 0};
  for (int l = 1; l <= levels; ++l) {
    std::vector<std::vector<double>> ll(h / 2, std::vector<double>(w / 2));
    double s_lh = 0, s_hl = 0, s_hh = 0;
    for (int y = 0; y < h / 2; ++y)
      for (int x = 0; x < w / 2; ++x) {
        const double A = a[2 * y][2 * x], B = a[2 * y][2 * x + 1], C = a[2 * y + 1][2 * x], D = a[2 * y + 1][2 * x + 1];
        ll[y][x] = (A + B + C + D) / 2;
        s_lh += std::pow((A + B - C - D) / 2, 2);
        s_hl += std::pow((A - B + C - D) / 2, 2);
        s_hh += std::pow((A - B - C + D) / 2, 2);
      }
    const double n = (h / 2.0) * (w / 2.0);
    if (l == 1) e.e_high = (s_lh / n + s_hl / n + s_hh / n) / 3.0;
    a = ll;
    h /= 2;
    w /= 2;
  }
  double s4 = 0;
  for (const auto& row : a)
    for (double v : row) s4 += std::pow(v, 4);
  e.e_low = s4 / (static_cast<double>(h) * w);
  return e;
}

}  // namespace vti::srw::ref
