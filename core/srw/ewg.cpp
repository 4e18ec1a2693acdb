#include "core/srw/ewg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/error.hpp"
#include "core/srw/flat_mask.hpp"

namespace vti::srw {

cv::Mat sobel_magnitude(const cv::Mat& unit) {
  cv::Mat out;
  sobel_magnitude(unit, out);
  return out;
}

void sobel_magnitude(const cv::Mat& unit, cv::Mat& out) {
  require(unit.type() == CV_32F && !unit.empty(), "sobel_magnitude expects a non-empty CV_32F image");
  require(out.data != unit.data, "sobel_magnitude cannot work in place");
  const int w = unit.cols, h = unit.rows;
  out.create(h, w, CV_32F);
  // Separable and fused (no gx/gy images): per row, vertical smooth s = up + 2*mid + down and
  // vertical difference d = down - up over a replicated-border copy, then the horizontal pass.
  // Plain arrays with __restrict so the compiler vectorises both passes; this is the hot loop.
  std::vector<float> s_buf(w + 2), d_buf(w + 2);
  float* __restrict s = s_buf.data();
  float* __restrict d = d_buf.data();
  for (int y = 0; y < h; ++y) {
    const float* __restrict up = unit.ptr<float>(std::max(y - 1, 0));
    const float* __restrict mid = unit.ptr<float>(y);
    const float* __restrict down = unit.ptr<float>(std::min(y + 1, h - 1));
    for (int x = 0; x < w; ++x) {
      s[x + 1] = up[x] + 2.f * mid[x] + down[x];
      d[x + 1] = down[x] - up[x];
    }
    s[0] = s[1];
    d[0] = d[1];
    s[w + 1] = s[w];
    d[w + 1] = d[w];
    float* __restrict o = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float gx = s[x + 2] - s[x];
      const float gy = d[x] + 2.f * d[x + 1] + d[x + 2];
      o[x] = std::sqrt(gx * gx + gy * gy);
    }
  }
}

namespace {

// Quantises the [0,1] image to `levels` bins shifted by `phase` of a bin:
// q = floor(v*(L-1) + 0.5 - phase). Phase 0 rounds to the nearest of L levels, phase 1/2 floors;
// both stay in [0, L-1], and full-scale 8-bit data maps one grey value to one bin in both.
template <class T>
const cv::Mat& quantise(const cv::Mat& unit, int levels, float phase, cv::Mat& q) {
  q.create(unit.size(), cv::DataType<T>::type);
  const float L = static_cast<float>(levels - 1);
  phase = 0.5f - phase;
  for (int y = 0; y < unit.rows; ++y) {
    const float* s = unit.ptr<float>(y);
    T* d = q.ptr<T>(y);
    for (int x = 0; x < unit.cols; ++x) {
      const float v = std::clamp(s[x], 0.f, 1.f) * L + phase;
      d[x] = static_cast<T>(std::clamp(static_cast<int>(v), 0, levels - 1));
    }
  }
  return q;
}

// 3x3 fast path. A value in a group of c equal values contributes log2(c) to sum_c c*log2(c), so
// H = log2(9) - (1/9) * sum_i log2(m_i), with m_i the multiplicity of window value i. The 36
// pairwise compares run pair by pair over a whole row (vectorised, 16 lanes for 8-bit bins); a
// 10-entry table turns multiplicities into logs. Several times faster than a sliding histogram,
// whose updates form a dependency chain through memory in flat areas.
template <class T>
void entropy_3x3(const cv::Mat& q, cv::Mat& out) {
  const int w = q.cols, h = q.rows;
  const size_t stride = static_cast<size_t>(w) + 2;
  std::vector<T> pad(3 * stride);
  std::vector<T> mult(9 * static_cast<size_t>(w));
  float log_table[10] = {0.f};
  for (int c = 1; c <= 9; ++c) log_table[c] = std::log2(static_cast<float>(c));
  const float log2_9 = std::log2(9.f), inv9 = 1.f / 9.f;
  for (int y = 0; y < h; ++y) {
    for (int k = 0; k < 3; ++k) {
      const T* src = q.ptr<T>(std::clamp(y - 1 + k, 0, h - 1));
      T* dst = pad.data() + k * stride;
      std::copy(src, src + w, dst + 1);
      dst[0] = src[0];
      dst[w + 1] = src[w - 1];
    }
    std::fill(mult.begin(), mult.end(), T{1});
    for (int i = 0; i < 9; ++i) {
      const T* __restrict vi = pad.data() + (i / 3) * stride + (i % 3);
      T* __restrict mi = mult.data() + static_cast<size_t>(i) * w;
      for (int j = i + 1; j < 9; ++j) {
        const T* __restrict vj = pad.data() + (j / 3) * stride + (j % 3);
        T* __restrict mj = mult.data() + static_cast<size_t>(j) * w;
        for (int x = 0; x < w; ++x) {
          const T e = static_cast<T>(vi[x] == vj[x]);
          mi[x] = static_cast<T>(mi[x] + e);
          mj[x] = static_cast<T>(mj[x] + e);
        }
      }
    }
    float* o = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      float s = 0.f;
      for (int i = 0; i < 9; ++i) s += log_table[mult[static_cast<size_t>(i) * w + x]];
      const float hv = std::max(0.f, log2_9 - inv9 * s);
      o[x] = std::min(o[x], hv);  // out starts at +inf or at the other phase's entropy
    }
  }
}

// Any odd patch: sliding histogram with the running sum S = sum_c c*log2(c), H = log2(n) - S/n.
void entropy_sliding(const cv::Mat& q, int patch, int levels, cv::Mat& out) {
  const int w = q.cols, h = q.rows, r = patch / 2, n = patch * patch;
  std::vector<double> f(n + 1, 0.0);
  for (int c = 1; c <= n; ++c) f[c] = c * std::log2(static_cast<double>(c));
  const double log2n = std::log2(static_cast<double>(n)), inv_n = 1.0 / n;
  std::vector<uint16_t> hist(levels, 0);
  std::vector<const uint16_t*> rows(patch);
  for (int y = 0; y < h; ++y) {
    for (int k = 0; k < patch; ++k) rows[k] = q.ptr<uint16_t>(std::clamp(y - r + k, 0, h - 1));
    double S = 0.0;
    auto add = [&](int x) {
      for (int k = 0; k < patch; ++k) {
        uint16_t& c = hist[rows[k][x]];
        S += f[c + 1] - f[c];
        ++c;
      }
    };
    auto remove = [&](int x) {
      for (int k = 0; k < patch; ++k) {
        uint16_t& c = hist[rows[k][x]];
        S += f[c - 1] - f[c];
        --c;
      }
    };
    for (int k = -r; k <= r; ++k) add(std::clamp(k, 0, w - 1));
    float* o = out.ptr<float>(y);
    for (int x = 0;; ++x) {
      o[x] = std::min(o[x], static_cast<float>(std::max(0.0, log2n - S * inv_n)));
      if (x + 1 >= w) break;
      remove(std::clamp(x - r, 0, w - 1));
      add(std::clamp(x + r + 1, 0, w - 1));
    }
    for (int k = -r; k <= r; ++k) remove(std::clamp(w - 1 + k, 0, w - 1));  // empty for the next row
  }
}

}  // namespace

cv::Mat local_entropy(const cv::Mat& unit, int patch, int levels, bool two_phase) {
  cv::Mat out, scratch;
  local_entropy(unit, patch, levels, two_phase, out, scratch);
  return out;
}

void local_entropy(const cv::Mat& unit, int patch, int levels, bool two_phase, cv::Mat& out, cv::Mat& q) {
  require(unit.type() == CV_32F && !unit.empty(), "local_entropy expects a non-empty CV_32F image");
  require(patch >= 1 && patch % 2 == 1, "entropy patch must be odd and positive", {"", 0, "entropy_patch"});
  require(levels >= 2 && levels <= 65536, "entropy levels must be in [2, 65536]", {"", 0, "entropy_levels"});
  out.create(unit.size(), CV_32F);
  out.setTo(cv::Scalar(std::numeric_limits<float>::infinity()));
  for (float phase : {0.f, 0.5f}) {
    if (phase > 0.f && !two_phase) break;
    if (patch == 3 && levels <= 256) entropy_3x3<uint8_t>(quantise<uint8_t>(unit, levels, phase, q), out);
    else if (patch == 3) entropy_3x3<uint16_t>(quantise<uint16_t>(unit, levels, phase, q), out);
    else entropy_sliding(quantise<uint16_t>(unit, levels, phase, q), patch, levels, out);
  }
}

cv::Mat combine_xi(const cv::Mat& grad, const cv::Mat& entropy, const SrwOptions& options) {
  cv::Mat xi;
  combine_xi(grad, entropy, options, xi);
  return xi;
}

void combine_xi(const cv::Mat& grad, const cv::Mat& entropy, const SrwOptions& options, cv::Mat& xi) {
  require(entropy.type() == CV_32F, "combine_xi expects a CV_32F entropy map");
  cv::Mat flat;
  cv::compare(entropy, options.tau_h, flat, cv::CMP_LE);
  combine_xi_flat(grad, flat, options, xi);
}

void combine_xi_flat(const cv::Mat& grad, const cv::Mat& flat, const SrwOptions& options, cv::Mat& xi) {
  require(grad.type() == CV_32F && flat.type() == CV_8U && grad.size() == flat.size(),
          "combine_xi_flat expects a CV_32F gradient and a CV_8U flat map of the same size");
  const double mean_g = cv::mean(grad)[0];
  const float thr = static_cast<float>(options.grad_mask_ratio * mean_g);
  const float pen = static_cast<float>(mean_g);
  xi.create(grad.size(), CV_32F);
  for (int y = 0; y < grad.rows; ++y) {
    const float* __restrict g = grad.ptr<float>(y);
    const uint8_t* __restrict f = flat.ptr<uint8_t>(y);
    float* __restrict o = xi.ptr<float>(y);
    for (int x = 0; x < grad.cols; ++x) {
      const float kept = g[x] >= thr ? g[x] : 0.f;
      const float penalty = f[x] ? pen : 0.f;
      o[x] = std::max(kept - penalty, 0.f);
    }
  }
}

cv::Mat point_weight_xi(const cv::Mat& unit, const SrwOptions& options) {
  cv::Mat xi;
  combine_xi_flat(sobel_magnitude(unit),
                  flat_mask(unit, options.entropy_patch, options.entropy_levels, options.entropy_two_phase, options.tau_h),
                  options, xi);
  return xi;
}

}  // namespace vti::srw
