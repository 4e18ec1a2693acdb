#include "core/srw/hnr.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/error.hpp"

namespace vti::srw {

HaarEnergies haar_energies(const cv::Mat& unit, int levels) {
  require(unit.type() == CV_32F, "haar_energies expects a CV_32F image");
  require(levels >= 1, "Haar levels must be >= 1", {"", 0, "haar_levels"});
  const int block = 1 << levels;
  int w = (unit.cols / block) * block, h = (unit.rows / block) * block;
  require(w > 0 && h > 0, "image too small for " + std::to_string(levels) + " Haar levels", {"", 0, "haar_levels"});
  HaarEnergies e;
  // One pass over row pairs. The finest details come from each 2x2 block. The coarsest
  // approximation needs no intermediate levels: after L orthonormal steps cA^L = (block sum) / 2^L
  // over its 2^L x 2^L block, so block sums are accumulated in one small row buffer (no
  // full-size temporaries, which cost page faults at frame rate).
  const int cw = w / 2, ch = h / 2, bw = w / block;
  std::vector<double> block_sum(bw, 0.0);
  double sum_lh = 0, sum_hl = 0, sum_hh = 0, s4 = 0;
  const double inv_scale = 1.0 / block;  // 1 / 2^L
  for (int y = 0; y < ch; ++y) {
    const float* r0 = unit.ptr<float>(2 * y);
    const float* r1 = unit.ptr<float>(2 * y + 1);
    float row_lh = 0, row_hl = 0, row_hh = 0;
    for (int x = 0; x < cw; ++x) {
      const float a = r0[2 * x], b = r0[2 * x + 1], c = r1[2 * x], d = r1[2 * x + 1];
      const float lh = 0.5f * (a + b - c - d), hl = 0.5f * (a - b + c - d), hh = 0.5f * (a - b - c + d);
      row_lh += lh * lh;
      row_hl += hl * hl;
      row_hh += hh * hh;
    }
    sum_lh += row_lh;
    sum_hl += row_hl;
    sum_hh += row_hh;
    for (int k = 0; k < 2; ++k) {
      const float* r = k == 0 ? r0 : r1;
      for (int bx = 0; bx < bw; ++bx) {
        float acc = 0.f;
        for (int x = bx * block; x < (bx + 1) * block; ++x) acc += r[x];
        block_sum[bx] += acc;
      }
    }
    if ((2 * y + 2) % block == 0) {
      for (double& v : block_sum) {
        const double c = v * inv_scale, c2 = c * c;
        s4 += c2 * c2;
        v = 0.0;
      }
    }
  }
  const double n1 = static_cast<double>(cw) * ch;
  e.e_high = (sum_lh + sum_hl + sum_hh) / (3.0 * n1);
  e.e_low = s4 / (static_cast<double>(bw) * (h / block));
  return e;
}

double hnr_score(const HaarEnergies& e, int bit_depth, double eps) {
  require(bit_depth >= 1 && bit_depth <= 16, "bit depth must be in [1, 16]", {"", 0, "bit_depth"});
  const double denom = e.e_low + eps;
  if (!(denom > 0)) return 0.0;  // all-black frame with eps = 0: no information
  return e.e_high / denom * std::ldexp(1.0, bit_depth);
}

double hnr(const HaarEnergies& e, int bit_depth, const SrwOptions& options) {
  return std::clamp(hnr_score(e, bit_depth, options.eps) * options.kappa, 0.0, 1.0);
}

}  // namespace vti::srw
