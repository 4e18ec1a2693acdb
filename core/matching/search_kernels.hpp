#pragma once
// The search's inner kernels, shared by the candidate gates and the set gates
// (candidate_search.cpp, set_gates.cpp): descriptor rows stored element-major, dot products
// along a row, the best of a cost curve and the sub-pixel refinements. Internal to the matcher.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/simd_clones.hpp"
#include "core/matching/candidate_trace.hpp"
#include "core/matching/dense_descriptor.hpp"
#include "core/matching/prepared_image.hpp"

namespace vti::matching::detail {

// Element groups of a descriptor: the full window and its four halves (left, right, top,
// bottom of the pixel). A window straddling a depth edge sees two disparities; its halves then
// disagree, which is how such matches are caught.
constexpr int kParts = 5;  // 1 x<0, 2 x>0, 3 y<0, 4 y>0 (0: the full window, or no half)

// Which halves each descriptor element belongs to.
struct Layout {
  explicit Layout(const DenseDescriptor& d) : n(d.size()), part_x(n), part_y(n) {
    for (int i = 0; i < n; ++i) {
      part_x[i] = d.side_x(i) < 0 ? 1 : (d.side_x(i) > 0 ? 2 : 0);
      part_y[i] = d.side_y(i) < 0 ? 3 : (d.side_y(i) > 0 ? 4 : 0);
    }
  }
  /// Squared norm of each half (out[1..4]) of one descriptor v; the sums run over the elements
  /// in order, as DescriptorRow's row-wise ones do.
  void half_norm2(const float* v, float out[kParts]) const {
    std::fill(out, out + kParts, 0.f);
    for (int i = 0; i < n; ++i) {
      const float q = v[i] * v[i];
      out[part_x[i]] += q;
      out[part_y[i]] += q;
    }
  }
  int n;
  std::vector<int> part_x, part_y;  // 1 / 2 (x < 0 / > 0), 3 / 4 (y < 0 / > 0), 0 = neither half
};

// The normalised descriptors of one image row, element-major (DenseDescriptor::extract_row),
// with each pixel's squared norm per half. Candidates are visited row by row and share the
// row; element-major storage lets every search below run over the disparities with unit
// stride, one descriptor element at a time (the per-disparity sums keep the element order,
// so each cost equals the plain dot product of the two descriptors bit for bit).
class DescriptorRow {
 public:
  DescriptorRow(const DenseDescriptor& d, const Layout& layout)
      : d_(d), lay_(layout), n_(d.size()), w_(d.width()), v_(static_cast<size_t>(n_) * w_), energy_(w_),
        norm2_(static_cast<size_t>(kParts) * w_) {}
  VTI_INLINE_INTO_CLONES void load(int y) {
    if (y == row_) return;
    row_ = y;
    d_.extract_row(y, v_.data(), energy_.data());
    have_norm2_ = false;
    span0_ = 0;
    span1_ = w_ - 1;
  }
  /// Only the columns [x0, x1] of row y (extract()'s values, bit for bit, as load()'s): a search
  /// in a narrow window needs a few descriptors, not the row. Columns outside are stale.
  VTI_INLINE_INTO_CLONES void load_span(int y, int x0, int x1) {
    row_ = -1;  // the next load() extracts the whole row anew
    span0_ = std::max(0, x0);
    span1_ = std::min(w_ - 1, x1);
    have_norm2_ = false;
    scratch_.resize(n_);
    for (int x = span0_; x <= span1_; ++x) {
      if (d_.valid(x, y)) {
        energy_[x] = d_.extract(x, y, scratch_.data());
      } else {
        energy_[x] = 0.f;
        std::fill(scratch_.begin(), scratch_.end(), 0.f);
      }
      for (int k = 0; k < n_; ++k) v_[static_cast<size_t>(k) * w_ + x] = scratch_[k];
    }
  }
  /// The loaded row has a descriptor with structure at x.
  bool ok(int x) const { return energy_[x] > 0; }
  float energy(int x) const { return energy_[x]; }
  /// Squared norm of the half `part` (1..4) of the descriptor at x; computed for the whole row
  /// on first use (only candidates that reach the half-window check need it).
  const float* norm2_row(int part) {
    if (!have_norm2_) compute_norm2();
    return norm2_.data() + static_cast<size_t>(part) * w_;
  }
  const float* energy_row() const { return energy_.data(); }
  const float* element(int k) const { return v_.data() + static_cast<size_t>(k) * w_; }
  void copy(int x, float* out) const {
    for (int k = 0; k < n_; ++k) out[k] = element(k)[x];
  }

 private:
  VTI_INLINE_INTO_CLONES void compute_norm2() {
    have_norm2_ = true;
    std::fill(norm2_.begin(), norm2_.end(), 0.f);
    for (int k = 0; k < n_; ++k) {
      const float* e = element(k);
      float* hx = norm2_.data() + static_cast<size_t>(lay_.part_x[k]) * w_;
      float* hy = norm2_.data() + static_cast<size_t>(lay_.part_y[k]) * w_;
      for (int x = span0_; x <= span1_; ++x) {
        const float q = e[x] * e[x];
        hx[x] += q;
        hy[x] += q;
      }
    }
  }
  const DenseDescriptor& d_;
  const Layout& lay_;
  int n_, w_;
  std::vector<float> v_, energy_, norm2_, scratch_;
  int row_ = -1;
  int span0_ = 0, span1_ = -1;  // the loaded columns
  bool have_norm2_ = false;
};

// dots[j] = a . (descriptor j of an element-major block: element k at b[k * stride + j]),
// j in [0, count). Each sum runs over the elements in order: the plain dot product, bit for bit.
VTI_INLINE_INTO_CLONES void dots_element_major(const float* a, int n, const float* b, size_t stride, int count, float* dots) {
  std::fill(dots, dots + count, 0.f);
  for (int k = 0; k < n; ++k) {
    const float ak = a[k];
    const float* e = b + k * stride;
    for (int j = 0; j < count; ++j) dots[j] += ak * e[j];
  }
}

// dots[j] = a . (descriptor of `row` at x0 + j), j in [0, count).
VTI_INLINE_INTO_CLONES void dots_along_row(const float* a, const DescriptorRow& row, int n, int x0, int count, float* dots) {
  dots_element_major(a, n, row.element(0) + x0, row.element(1) - row.element(0), count, dots);
}

// Costs 1 - a . (descriptor of `row` at x0 + j) into cost[count - 1 - j] (so cost[i] belongs to
// the disparity d_lo + i of a search whose right pixels run x0 .. x0 + count - 1 from d_hi
// down), and 1 where the right pixel has no descriptor on content (`ok`: the right image's
// `inner` row). Branch-free, so it vectorises; `dots` is scratch of `count` values.
VTI_INLINE_INTO_CLONES void costs_along_row(const float* a, const DescriptorRow& row, int n, const uint8_t* ok, int x0, int count,
                                           float* dots, float* cost) {
  dots_along_row(a, row, n, x0, count, dots);
  const uint8_t* okx = ok + x0;
  const float* en = row.energy_row() + x0;
  for (int j = 0; j < count; ++j) cost[count - 1 - j] = (okx[j] != 0) & (en[j] > 0.f) ? 1.f - dots[j] : 1.f;
}

// The halves' dots (dots[part * count + j], part 1..4) of a against the descriptors of `row`
// at x0 + j.
VTI_INLINE_INTO_CLONES void half_dots_along_row(const float* a, const DescriptorRow& row, const Layout& lay, int x0, int count, float* dots) {
  std::fill(dots, dots + static_cast<size_t>(kParts) * count, 0.f);
  for (int k = 0; k < lay.n; ++k) {
    const float ak = a[k];
    const float* e = row.element(k) + x0;
    float* hx = dots + static_cast<size_t>(lay.part_x[k]) * count;
    float* hy = dots + static_cast<size_t>(lay.part_y[k]) * count;
    for (int j = 0; j < count; ++j) {
      const float w = ak * e[j];
      hx[j] += w;
      hy[j] += w;
    }
  }
}

struct SearchResult {
  int best = 0;          // index into the cost array
  double cost = 1, second = 1;
};

// Best and second-best. The runner-up is taken at least 2 steps away, so the best's own flank
// does not count.
inline SearchResult best_of(const float* cost, int n) {
  SearchResult r;
  r.best = static_cast<int>(std::min_element(cost, cost + n) - cost);
  r.cost = cost[r.best];
  r.second = 2.0;
  const int lo = r.best - 1, hi = r.best + 1;
  for (int i = 0; i < n; ++i)
    if (i < lo || i > hi) r.second = std::min<double>(r.second, cost[i]);
  return r;
}

// The trace's strongest local minima of a cost curve (strict on the left, so a flat bottom counts
// once), best first; ties keep the lower disparity first, as the search's own best does.
inline void record_minima(const float* cost, int n, int d0, CandidateTrace* t) {
  constexpr int K = CandidateTrace::kTraceMinima;
  float c[K];
  int at[K], m = 0;
  for (int i = 1; i + 1 < n; ++i) {
    if (!(cost[i] < cost[i - 1] && cost[i] <= cost[i + 1])) continue;
    if (m == K && cost[i] >= c[K - 1]) continue;
    int j = m < K ? m++ : K - 1;
    for (; j > 0 && c[j - 1] > cost[i]; --j) {
      c[j] = c[j - 1];
      at[j] = at[j - 1];
    }
    c[j] = cost[i];
    at[j] = i;
  }
  for (int k = 0; k < m; ++k) {
    t->minima_d[k] = d0 + at[k];
    t->minima_score[k] = 1.0 - c[k];
  }
}

// Parabolic sub-pixel offset of the minimum at index i (needs both neighbours).
inline double subpixel(const float* cost, int n, int i) {
  if (i <= 0 || i >= n - 1) return 0.0;
  const double cm = cost[i - 1], c0 = cost[i], cp = cost[i + 1];
  const double den = cm - 2 * c0 + cp;
  return den > 1e-9 ? std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) : 0.0;
}

// Scratch of the fine sub-pixel search, reused across candidates.
struct FineScratch {
  std::vector<float> cost, desc, energy, dots;
  std::vector<double> x;
  std::vector<int> at;
};

struct FineResult {
  double disparity = NAN;
  double cost = NAN, curvature = NAN;  // at the fine minimum (curvature NaN on the window's edge)
};

// The fine search on interpolated descriptors over [d1 - 1, d1 + 1] in steps of `step`, then a
// parabola: the left descriptor `dl` (n elements) of the pixel (x, y) against the right image's.
// A parabola through three integer samples of a broad pooled cost is biased towards the integers.
VTI_INLINE_INTO_CLONES FineResult fine_disparity(const float* dl, int n, const PreparedImage& right, int x, int y, int d1, double step,
                                                FineScratch& s) {
  const int steps = static_cast<int>(std::lround(1.0 / step));
  s.cost.assign(2 * steps + 1, 1.f);
  // The usable positions' descriptors at once, element-major, and their costs in one pass.
  s.x.clear();
  s.at.clear();
  for (int i = -steps; i <= steps; ++i) {
    const double xr = x - (d1 + i * step);
    if (!right.subpixel_window_on_content(xr, y)) continue;
    s.x.push_back(xr);
    s.at.push_back(i + steps);
  }
  const int m = static_cast<int>(s.x.size());
  s.desc.resize(static_cast<size_t>(n) * m);
  s.energy.resize(m);
  s.dots.resize(m);
  right.descriptor->extract_subpixel_many(s.x.data(), m, y, s.desc.data(), s.energy.data());
  dots_element_major(dl, n, s.desc.data(), m, m, s.dots.data());
  for (int j = 0; j < m; ++j) s.cost[s.at[j]] = 1.f - s.dots[j];
  const int b = static_cast<int>(std::min_element(s.cost.begin(), s.cost.end()) - s.cost.begin());
  FineResult r;
  r.disparity = d1 + (b - steps + subpixel(s.cost.data(), static_cast<int>(s.cost.size()), b)) * step;
  r.cost = s.cost[b];
  if (b > 0 && b + 1 < static_cast<int>(s.cost.size())) r.curvature = (s.cost[b - 1] - 2.0 * s.cost[b] + s.cost[b + 1]) / (step * step);
  return r;
}

}  // namespace vti::matching::detail
