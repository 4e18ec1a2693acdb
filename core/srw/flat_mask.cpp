#include "core/srw/flat_mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/common/error.hpp"
#include "core/srw/ewg.hpp"

namespace vti::srw {

namespace {

// Entropies (bits) of the 3x3 partitions 8/1 and 7/2; see the header.
double entropy_8_1() { return std::log2(9.0) - 8.0 * 3.0 / 9.0; }
double entropy_7_2() { return std::log2(9.0) - (7.0 * std::log2(7.0) + 2.0) / 9.0; }
constexpr double kTieBits = 1e-6;

// Quantises the [0,1] image like local_entropy (q = floor(v*(L-1) + 1/2 - phase), clamped to
// [0, L-1]) into a (h+2) x (w+2) byte plane with a replicated one-pixel border, so the 3x3
// windows of output row y are rows y, y+1, y+2 of the plane and need no per-row copies.
void quantise_padded(const cv::Mat& unit, int levels, float phase, uint8_t* plane, size_t stride) {
  const int w = unit.cols, h = unit.rows;
  const float L = static_cast<float>(levels - 1), offset = 0.5f - phase;
  for (int y = 0; y < h; ++y) {
    const float* __restrict s = unit.ptr<float>(y);
    uint8_t* __restrict d = plane + (y + 1) * stride + 1;
    for (int x = 0; x < w; ++x) {
      // v lies in [0, L + 1/2]: truncation is floor and already <= L, so no integer clamp is
      // needed and the loop vectorises (with -fno-trapping-math, see CMakeLists.txt).
      const float v = std::min(std::max(s[x], 0.f), 1.f) * L + offset;
      d[x] = static_cast<uint8_t>(static_cast<int>(v));
    }
    d[-1] = d[0];
    d[w] = d[w - 1];
  }
  std::memcpy(plane, plane + stride, stride);
  std::memcpy(plane + (h + 1) * stride, plane + h * stride, stride);
}

// out[x] |= 255 where at least `need` of the 9 window bins are equal. If 8 or 9 of 9 are equal,
// at most one of the first two window values differs from the common bin, so counting the
// matches of window values 0 and 1 is enough. Branch-free byte loops: they vectorise.
void mark_flat_row(const uint8_t* r0, const uint8_t* r1, const uint8_t* r2, int w, int need, uint8_t* __restrict out) {
  const int need_others = need - 1;  // matches besides the value itself
  for (int x = 0; x < w; ++x) {
    const uint8_t v[9] = {r0[x], r0[x + 1], r0[x + 2], r1[x], r1[x + 1], r1[x + 2], r2[x], r2[x + 1], r2[x + 2]};
    int c0 = 0, c1 = 0;
    for (int i = 1; i < 9; ++i) c0 += v[i] == v[0];
    for (int i = 2; i < 9; ++i) c1 += v[i] == v[1];
    c1 += v[0] == v[1];
    const bool flat = c0 >= need_others || c1 >= need_others;
    out[x] = static_cast<uint8_t>(out[x] | (flat ? 255 : 0));
  }
}

}  // namespace

int flat_min_multiplicity(int patch, int levels, double tau_h) {
  if (patch != 3 || levels < 2 || levels > 256 || !(tau_h >= 0.0)) return 0;
  const double e81 = entropy_8_1(), e72 = entropy_7_2();
  if (tau_h < e81 - kTieBits) return 9;
  if (tau_h > e81 + kTieBits && tau_h < e72 - kTieBits) return 8;
  return 0;
}

cv::Mat flat_mask(const cv::Mat& unit, int patch, int levels, bool two_phase, double tau_h) {
  cv::Mat out, scratch;
  flat_mask(unit, patch, levels, two_phase, tau_h, out, scratch);
  return out;
}

void flat_mask(const cv::Mat& unit, int patch, int levels, bool two_phase, double tau_h, cv::Mat& out,
               cv::Mat& scratch) {
  require(unit.type() == CV_32F && !unit.empty(), "flat_mask expects a non-empty CV_32F image");
  const int need = flat_min_multiplicity(patch, levels, tau_h);
  if (need == 0) {
    // General path: the entropy itself (validates patch and levels).
    cv::Mat q;
    local_entropy(unit, patch, levels, two_phase, scratch, q);
    cv::compare(scratch, tau_h, out, cv::CMP_LE);
    return;
  }
  const int w = unit.cols, h = unit.rows;
  const size_t stride = static_cast<size_t>(w) + 2;
  const int phases = two_phase ? 2 : 1;
  scratch.create(phases * (h + 2), static_cast<int>(stride), CV_8U);
  out.create(unit.size(), CV_8U);
  out.setTo(cv::Scalar(0));
  // H = min over the grids, so H <= tau_h iff some grid is flat: OR the per-grid indicators.
  for (int p = 0; p < phases; ++p) {
    uint8_t* plane = scratch.ptr<uint8_t>(p * (h + 2));
    quantise_padded(unit, levels, p == 0 ? 0.f : 0.5f, plane, stride);
    for (int y = 0; y < h; ++y)
      mark_flat_row(plane + y * stride, plane + (y + 1) * stride, plane + (y + 2) * stride, w, need, out.ptr<uint8_t>(y));
  }
}

}  // namespace vti::srw
