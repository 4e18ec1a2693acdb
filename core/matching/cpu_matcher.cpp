#include "core/matching/cpu_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <numeric>
#include <unordered_map>

#include "core/common/error.hpp"
#include "core/common/simd_clones.hpp"
#include "core/thermal/column_pattern.hpp"

namespace vti::matching {

namespace {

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
// does not count; with `basin`, outside the whole basin the best sits in (the costs rising
// monotonically on both sides), so a broad minimum is not its own competitor.
SearchResult best_of(const float* cost, int n, bool basin = false) {
  SearchResult r;
  r.best = static_cast<int>(std::min_element(cost, cost + n) - cost);
  r.cost = cost[r.best];
  r.second = 2.0;
  int lo = r.best - 1, hi = r.best + 1;
  if (basin) {
    while (lo > 0 && cost[lo - 1] >= cost[lo]) --lo;
    while (hi < n - 1 && cost[hi + 1] >= cost[hi]) ++hi;
  }
  for (int i = 0; i < n; ++i)
    if (i < lo || i > hi) r.second = std::min<double>(r.second, cost[i]);
  return r;
}

// The trace's strongest local minima of a cost curve (strict on the left, so a flat bottom counts
// once), best first; ties keep the lower disparity first, as the search's own best does.
void record_minima(const float* cost, int n, int d0, CandidateTrace* t) {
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

// The first match in [begin, end) on a row at or below y, for matches in row order (candidate
// order: top to bottom).
std::vector<RectifiedMatch>::const_iterator first_on_or_below_row(std::vector<RectifiedMatch>::const_iterator begin,
                                                                  std::vector<RectifiedMatch>::const_iterator end, double y) {
  return std::lower_bound(begin, end, y, [](const RectifiedMatch& m, double v) { return m.left.y() < v; });
}

// Parabolic sub-pixel offset of the minimum at index i (needs both neighbours).
double subpixel(const float* cost, int n, int i) {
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

// Scratch of the second view's search, reused across candidates.
struct SecondViewScratch {
  std::vector<float> desc, dots, cost;
};

// A candidate's cost curve in the second pair over the depths of the first pair's disparities
// [dlo, dlo + nd - 1]: cost[i] belongs to the second pair's integer disparity lo + i of the
// candidate rounded to its nearest column (its disparity there is d_b - shift).
struct SecondCurve {
  double scale = 0, shift = 0;
  int lo = 0, n = 0;
  const float* cost = nullptr;  // SecondViewScratch::cost
  /// The first pair's disparity of the second pair's index i (fractional).
  double first_disparity(double i) const { return (lo + i + shift) / scale; }
};

// False where the candidate has no descriptor in the second pair's frame or its range there is
// empty.
VTI_INLINE_INTO_CLONES bool second_view_curve(const SecondView& sv, DescriptorRow& row, const cv::Point& p, int dlo, int nd,
                                             SecondViewScratch& s, SecondCurve* c) {
  Vec2 q;
  if (!sv.map(p.x, p.y, &q, &c->scale)) return false;
  const DenseDescriptor &L = *sv.left->descriptor, &R = *sv.right->descriptor;
  const int xb = static_cast<int>(std::lround(q.x())), yb = static_cast<int>(std::lround(q.y()));
  if (xb < 0 || yb < 0 || xb >= L.width() || yb >= L.height() || !L.valid(xb, yb) || !sv.left->inner.at<uint8_t>(yb, xb)) return false;
  const int n = L.size();
  s.desc.resize(n);
  if (L.extract(xb, yb, s.desc.data()) <= 0) return false;
  c->shift = q.x() - xb;
  const int r = R.radius(), W = R.width();
  c->lo = std::max(static_cast<int>(std::floor(c->scale * dlo - c->shift)), xb - (W - 1 - r));
  const int hi = std::min(static_cast<int>(std::ceil(c->scale * (dlo + nd - 1) - c->shift)), xb - r);
  if (hi - c->lo < 2) return false;
  c->n = hi - c->lo + 1;
  row.load_span(yb, xb - hi, xb - c->lo);
  s.dots.resize(c->n);
  s.cost.resize(c->n);
  costs_along_row(s.desc.data(), row, n, sv.right->inner.ptr<uint8_t>(yb), xb - hi, c->n, s.dots.data(), s.cost.data());
  c->cost = s.cost.data();
  return true;
}

// Averages the second view's cost into `cost` (cost[j]: the first pair's disparity dlo + j) at
// the same depth, interpolated between the second pair's integer disparities.
void average_second_view(const SecondCurve& c, int dlo, int nd, float* cost) {
  for (int j = 0; j < nd; ++j) {
    const double db = c.scale * (dlo + j) - c.shift - c.lo;
    float cb = 1.f;
    if (db >= 0 && db <= c.n - 1) {
      const int i0 = std::min(static_cast<int>(db), c.n - 2);
      const float t = static_cast<float>(db - i0);
      cb = (1.f - t) * c.cost[i0] + t * c.cost[i0 + 1];
    }
    cost[j] = 0.5f * (cost[j] + cb);
  }
}

}  // namespace

SecondView SecondView::between(const StereoRectifier& first, const StereoRectifier& second) {
  SecondView v;
  v.R_b_a = second.R_rl_l() * first.R_rl_l().transpose();
  v.rect_a = first.rectified();
  v.rect_b = second.rectified();
  v.fb_a = first.fb();
  v.fb_b = second.fb();
  return v;
}

bool SecondView::map(double x, double y, Vec2* xy_b, double* scale) const {
  Vec3 ray_a;
  if (!rect_a.unproject(Vec2(x, y), &ray_a) || ray_a.z() <= 0) return false;
  const Vec3 ray_b = R_b_a * ray_a;
  if (ray_b.z() <= 1e-6 || !rect_b.project(ray_b, xy_b)) return false;
  // One point at depth z_a along the first frame's axis lies at z_b = z_a * ray_b.z / ray_a.z.
  *scale = fb_b / fb_a * ray_a.z() / ray_b.z();
  return true;
}

double estimate_noise_sigma(const cv::Mat& img, const cv::Mat& valid) {
  require(img.type() == CV_8UC1, "estimate_noise_sigma expects CV_8UC1");
  // Immerkaer (1996): the mask (1 -2 1; -2 4 -2; 1 -2 1) is the difference of two Laplacians,
  // zero on constant and linear intensity; on i.i.d. noise of sigma its response has standard
  // deviation 6 sigma. On 8-bit pixels the response is an integer in [-4080, 4080], so a
  // histogram of its magnitude gives the median exactly, without sorting the pixels.
  cv::Mat ok;
  if (!valid.empty()) cv::erode(valid, ok, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<uint32_t> hist(16 * 255 + 1, 0);
  size_t count = 0;
  for (int y = 1; y < img.rows - 1; ++y) {
    const uint8_t* a = img.ptr<uint8_t>(y - 1);
    const uint8_t* b = img.ptr<uint8_t>(y);
    const uint8_t* c = img.ptr<uint8_t>(y + 1);
    const uint8_t* m = ok.empty() ? nullptr : ok.ptr<uint8_t>(y);
    for (int x = 1; x < img.cols - 1; ++x) {
      if (m && !m[x]) continue;
      const int r = (a[x - 1] + a[x + 1] + c[x - 1] + c[x + 1]) - 2 * (a[x] + c[x] + b[x - 1] + b[x + 1]) + 4 * b[x];
      ++hist[std::abs(r)];
      ++count;
    }
  }
  if (count == 0) return 0.0;
  // The element of rank count/2 (0-based), as std::nth_element would place it.
  size_t seen = 0;
  int median = 0;
  while (seen + hist[median] <= count / 2) seen += hist[median++];
  // Median of |N(0, s)| = 0.6745 s: robust to the minority of pixels that sit on edges.
  return median / (0.6745 * 6.0);
}

const char* candidate_fate_name(CandidateFate f) {
  static const char* const names[] = {"accepted", "no_descriptor", "no_guide", "guide_edge", "range_edge", "score", "uniqueness", "margin",
                                      "second_view", "clipped", "curvature", "energy", "tir_centre", "split", "left_right", "coarse", "support"};
  const int i = static_cast<int>(f);
  return i >= 0 && i < static_cast<int>(CandidateFate::kCount) ? names[i] : "?";
}

namespace {

// Integral image (CV_32S) of a 0/255 mask: counts of set pixels in any box.
cv::Mat integral_of_mask(const cv::Mat& mask) {
  cv::Mat i;
  cv::integral(mask / 255, i, CV_32S);
  return i;
}

// The descriptors of levels 1..levels of the image's pyramid, with `p`'s descriptor settings.
std::vector<std::shared_ptr<const DenseDescriptor>> coarse_descriptors(const cv::Mat& image, const PreparedImage& p, int levels) {
  std::vector<std::shared_ptr<const DenseDescriptor>> out;
  cv::Mat level = image;
  for (int l = 1; l <= levels; ++l) {
    cv::Mat down;
    cv::pyrDown(level, down);
    level = down;
    out.push_back(std::make_shared<const DenseDescriptor>(level, parse_descriptor_kind(p.descriptor_kind), static_cast<float>(p.ngf_eps),
                                                          static_cast<float>(p.ngf2_coarse_weight)));
  }
  return out;
}

}  // namespace

PreparedImage prepare_image(const cv::Mat& image, const cv::Mat& valid, const CpuMatcherOptions& opt) {
  require(image.type() == CV_8UC1, "match_rectified expects CV_8UC1 images");
  PreparedImage p;
  p.image = image;
  p.valid = valid;
  p.descriptor_kind = opt.descriptor;
  p.ngf_eps = opt.ngf_eps;
  p.ngf2_coarse_weight = opt.ngf2_coarse_weight;
  // The sigma-1 gradients rank the candidates and check the centre edge; GOH and NGF are built
  // from the same ones.
  DenseDescriptor::smoothed_gradients(image, &p.gx, &p.gy);
  p.descriptor = std::make_shared<const DenseDescriptor>(image, parse_descriptor_kind(opt.descriptor), static_cast<float>(opt.ngf_eps),
                                                         static_cast<float>(opt.ngf2_coarse_weight), p.gx, p.gy);
  // Pixels whose whole descriptor window (plus the gradient/blur support) has image content.
  if (valid.empty()) {
    p.inner = cv::Mat(image.size(), CV_8U, cv::Scalar(255));
  } else {
    require(valid.size() == image.size() && valid.type() == CV_8U, "validity mask must be CV_8U of the image size");
    const int k = 2 * (p.descriptor->radius() + 3) + 1;
    cv::erode(valid, p.inner, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
              cv::Scalar(0));
  }
  // The image's own pixel noise (grey levels), for the noise-relative floors and the trace.
  p.noise_sigma = estimate_noise_sigma(image, p.inner);
  if (opt.coarse_tolerance_px > 0) p.coarse = coarse_descriptors(image, p, std::max(1, opt.coarse_levels));
  if (opt.max_clipped_fraction < 1.0) {
    p.clipped_level = opt.clip_level;
    p.clipped_integral = integral_of_mask(image >= opt.clip_level);
  }
  return p;
}

PreparedImage PreparedImage::mirrored() const {
  // The noise estimate's mask and median are mirror-symmetric and exact on 8-bit pixels: it
  // carries over. Every image gets a new buffer (a copied cv::Mat header shares this one's
  // pixels, which cv::flip would overwrite).
  PreparedImage m = *this;
  for (cv::Mat* a : {&m.image, &m.valid, &m.inner, &m.gx, &m.gy}) a->release();
  cv::flip(image, m.image, 1);
  if (!valid.empty()) cv::flip(valid, m.valid, 1);
  cv::flip(inner, m.inner, 1);  // the erosion's square is symmetric: flipping commutes with it
  cv::flip(gx, m.gx, 1);
  m.gx = -m.gx;
  cv::flip(gy, m.gy, 1);
  m.descriptor = std::make_shared<const DenseDescriptor>(descriptor->mirrored());
  // Built anew from the mirrored image: pyrDown commutes with the mirror only on odd widths.
  if (!coarse.empty()) m.coarse = coarse_descriptors(m.image, m, static_cast<int>(coarse.size()));
  if (!clipped_integral.empty()) m.clipped_integral = integral_of_mask(m.image >= clipped_level);  // not a flip of the integral
  return m;
}

namespace {

// Only the gradient across the epipolar line (x) constrains a row search; an edge parallel to
// the row slides along it (aperture problem), so candidates are ranked by |g_x| with a penalty
// when the edge runs near-horizontally.
inline float ranked_gradient(float gx, float gy) { return std::abs(gx) * std::min(1.f, 2.f * std::abs(gx) / (std::abs(gy) + 1e-3f)); }

}  // namespace

std::vector<cv::Point> select_candidates(const PreparedImage& left, const CpuMatcherOptions& opt) {
  // The strongest ranked gradient per grid cell: coverage over the whole image.
  const int W = left.image.cols, H = left.image.rows, c = opt.grid_cell_px, r = left.descriptor->radius();
  cv::Mat mag(left.image.size(), CV_32F);
  for (int y = 0; y < H; ++y) {
    const float* px = left.gx.ptr<float>(y);
    const float* py = left.gy.ptr<float>(y);
    float* m = mag.ptr<float>(y);
    for (int x = 0; x < W; ++x) m[x] = ranked_gradient(px[x], py[x]);
  }
  // An edge only a few noise sigmas strong is as likely the sensor's noise as the scene (dark
  // RGB): the candidate floor follows the image's own noise level.
  const float floor_ = static_cast<float>(opt.noise_snr_rgb > 0 ? std::max(opt.min_gradient, opt.noise_snr_rgb * left.noise_sigma)
                                                                : opt.min_gradient);
  std::vector<cv::Point> cand;
  for (int y0 = r; y0 < H - r; y0 += c)
    for (int x0 = r; x0 < W - r; x0 += c) {
      float best = floor_;
      cv::Point p(-1, -1);
      for (int y = y0; y < std::min(y0 + c, H - r); ++y) {
        const float* m = mag.ptr<float>(y);
        const uint8_t* ok = left.inner.ptr<uint8_t>(y);
        for (int x = x0; x < std::min(x0 + c, W - r); ++x)
          if (m[x] >= best && ok[x]) { best = m[x]; p = {x, y}; }
      }
      if (p.x >= 0) cand.push_back(p);
    }
  std::sort(cand.begin(), cand.end(), [](const cv::Point& a, const cv::Point& b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
  return cand;
}

std::vector<RectifiedMatch> match_rectified(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                            const CpuMatcherOptions& opt, int* candidates_out, const cv::Mat& valid_left,
                                            const cv::Mat& valid_right, std::vector<CandidateTrace>* trace) {
  // prepare_image checks each image's type, match_prepared their sizes.
  return match_prepared(prepare_image(left, valid_left, opt), prepare_image(right, valid_right, opt), d_min, d_max, opt, candidates_out,
                        trace);
}

VTI_SIMD_CLONES std::vector<RectifiedMatch> match_prepared(const PreparedImage& left_in, const PreparedImage& right_in, double d_min,
                                                           double d_max, const CpuMatcherOptions& opt, int* candidates_out,
                                                           std::vector<CandidateTrace>* trace, TraceDetail detail,
                                                           const CandidateWindow* window, const SecondView* second) {
  const bool details = trace && detail == TraceDetail::kFull;
  const cv::Mat &left = left_in.image, &right = right_in.image;
  require(left.size() == right.size(), "match_rectified expects rectified images of one size");
  require(d_max >= d_min, "empty disparity range", {"", 0, "depth range"});
  for (const PreparedImage* p : {&left_in, &right_in})
    require(p->descriptor_kind == opt.descriptor && p->ngf_eps == opt.ngf_eps && p->ngf2_coarse_weight == opt.ngf2_coarse_weight,
            "match_prepared: an image was prepared with other descriptor settings than the options'");
  const DescriptorKind kind = parse_descriptor_kind(opt.descriptor);
  const float eps = static_cast<float>(opt.ngf_eps);
  const float cw = static_cast<float>(opt.ngf2_coarse_weight);
  const DenseDescriptor &L = *left_in.descriptor, &R = *right_in.descriptor;
  const Layout lay(L);
  const int n = L.size(), W = left.cols, H = left.rows;
  const cv::Mat &ok_l = left_in.inner, &ok_r = right_in.inner;

  const cv::Mat &gx = left_in.gx, &gy = left_in.gy;
  // The same gradient on the TIR side, for the centre check (edge seen in both modalities) and
  // the trace.
  const cv::Mat &rgx = right_in.gx, &rgy = right_in.gy;
  const double cos2_min = std::cos(2.0 * opt.max_orientation_diff_deg * M_PI / 180.0);
  // Each image's own pixel noise (grey levels), for the noise-relative floors and the trace.
  const double noise_l = left_in.noise_sigma, noise_r = right_in.noise_sigma;
  // The TIR centre edge's floor: the fixed one, raised to the noise-relative one when that is on.
  const double tir_floor = std::max(opt.min_tir_gradient, opt.noise_snr_tir > 0 ? opt.noise_snr_tir * noise_r : 0.0);
  const int r = L.radius();
  const bool windowed = window && window->centre;  // else at most a candidate list
  std::vector<cv::Point> own_candidates;
  if (!(window && window->candidates)) own_candidates = select_candidates(left_in, opt);
  const std::vector<cv::Point>& cand = window && window->candidates ? *window->candidates : own_candidates;
  if (candidates_out) *candidates_out = static_cast<int>(cand.size());

  // Optional dense guide on a coarse level: each candidate then searches only near it.
  cv::Mat guide;
  const double gs = std::ldexp(1.0, std::max(0, opt.guide_level));
  if (opt.guide_level > 0) {
    cv::Mat lg = left, rg = right;
    for (int l = 0; l < opt.guide_level; ++l) {
      cv::Mat a, b;
      cv::pyrDown(lg, a);
      cv::pyrDown(rg, b);
      lg = a;
      rg = b;
    }
    auto content = [&](const cv::Mat& valid) {
      if (valid.empty()) return cv::Mat();
      cv::Mat m;
      cv::resize(valid, m, lg.size(), 0, 0, cv::INTER_NEAREST);
      return m;
    };
    const int glo = static_cast<int>(std::floor(d_min / gs)), ghi = static_cast<int>(std::ceil(d_max / gs));
    if (ghi > glo + 2) guide = sgm_disparity(lg, rg, content(left_in.valid), content(right_in.valid), kind, glo, ghi, opt.guide, eps, cw);
  }

  // Clipped pixels: integral images of the clipped masks (>= clip_level; <= 5 for the trace only).
  // The prepared images' clipped integrals when they were built with this clip level.
  auto clipped_of = [&](const PreparedImage& p) {
    return !p.clipped_integral.empty() && p.clipped_level == opt.clip_level ? p.clipped_integral
                                                                             : integral_of_mask(p.image >= opt.clip_level);
  };
  const bool clip_check = opt.max_clipped_fraction < 1.0;
  cv::Mat sat_l, sat_r, dark_l, dark_r;
  if (details || clip_check) {
    sat_l = clipped_of(left_in);
    sat_r = clipped_of(right_in);
  }
  if (details) {
    dark_l = integral_of_mask(left <= 5);
    dark_r = integral_of_mask(right <= 5);
  }
  auto box_fraction = [&](const cv::Mat& ii, int x, int y, int rad) {
    const int x0 = std::max(0, x - rad), y0 = std::max(0, y - rad), x1 = std::min(W, x + rad + 1), y1 = std::min(H, y + rad + 1);
    const int s = ii.at<int>(y1, x1) - ii.at<int>(y0, x1) - ii.at<int>(y1, x0) + ii.at<int>(y0, x0);
    return s / double(std::max(1, (x1 - x0) * (y1 - y0)));
  };

  DescriptorRow left_row(L, lay), right_row(R, lay);
  std::optional<DescriptorRow> second_row;  // the second view's right image (same layout: same descriptor settings)
  SecondViewScratch second_scratch;
  SecondCurve second_curve;  // the current candidate's (set anew where used)
  const bool average_second = opt.second_view == "average";
  if (second) {
    require(opt.uses_second_view(), "match_prepared: a second view given with cpu.second_view off");
    require(second->left && second->right && second->left->descriptor_kind == opt.descriptor &&
                second->right->descriptor_kind == opt.descriptor && second->left->descriptor->size() == n,
            "match_prepared: the second view's images were prepared with other descriptor settings than the options'");
    second_row.emplace(*second->right->descriptor, lay);
  }
  const bool split = opt.split_tolerance_px > 0;
  std::vector<float> cost[kParts], back, dl(n), dr(n), dots;
  FineScratch fine_scratch;
  std::vector<RectifiedMatch> out;
  std::vector<size_t> out_trace;  // trace index of each match in `out`
  if (trace) trace->clear();
  // Records a candidate's fate (diagnostics only) with the check values computed so far; `d`
  // is its best disparity so far.
  CandidateTrace cur;
  auto fate = [&](const cv::Point& p, CandidateFate f, double d) {
    if (!trace) return;
    cur.left = Vec2(p.x, p.y);
    cur.disparity = d;
    cur.fate = f;
    trace->push_back(cur);
  };
  const int dlo_all = static_cast<int>(std::ceil(d_min)), dhi_all = static_cast<int>(std::floor(d_max));
  // The half-width of the window the search was restricted to (a guide or the caller's window).
  const double g_radius = windowed ? window->radius_px : opt.guide_radius_px;
  std::vector<double> out_centre;  // the window centre of each match in `out` (NaN: whole range)
  for (const auto& p : cand) {
    cur = CandidateTrace{};
    cur.gradient = ranked_gradient(gx.at<float>(p.y, p.x), gy.at<float>(p.y, p.x));
    cur.noise_left = noise_l;
    cur.noise_right = noise_r;
    cur.rgb_gradient = std::hypot(gx.at<float>(p.y, p.x), gy.at<float>(p.y, p.x));
    if (details) {
      cur.rgb_sat = box_fraction(sat_l, p.x, p.y, r);
      cur.rgb_dark = box_fraction(dark_l, p.x, p.y, r);
    }
    // The left row is loaded only for the left-right check (few candidates get there): until
    // then the candidate's own descriptor is all the search needs (extract() equals extract_row()).
    if (!windowed) right_row.load(p.y);
    const float energy_left = L.valid(p.x, p.y) ? L.extract(p.x, p.y, dl.data()) : 0.f;
    if (energy_left <= 0) { fate(p, CandidateFate::kNoDescriptor, NAN); continue; }
    // Right pixel x - d must have a full descriptor.
    int dlo = std::max(dlo_all, p.x - (W - 1 - r)), dhi = std::min(dhi_all, p.x - r);
    double g = NAN;
    if (opt.guide_level > 0) {
      const int gx_ = std::min(guide.cols - 1, static_cast<int>(std::lround(p.x / gs)));
      const int gy_ = std::min(guide.rows - 1, static_cast<int>(std::lround(p.y / gs)));
      if (!guide.empty()) g = gs * guide.at<float>(gy_, gx_);
      cur.guide = g;
      if (!std::isfinite(g)) { fate(p, CandidateFate::kNoGuide, NAN); continue; }
      if (opt.guide_edge_rel > 0) {
        // Depth edge in the guide: a window there mixes two disparities and the GT of its centre
        // pixel is either side; such matches are the least precise (README, depth-edge rates).
        float lo = INFINITY, hi = -INFINITY;
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) {
            const int u = std::clamp(gx_ + i, 0, guide.cols - 1), v = std::clamp(gy_ + j, 0, guide.rows - 1);
            const float q = guide.at<float>(v, u);
            if (!std::isfinite(q)) { lo = -INFINITY; continue; }
            lo = std::min(lo, q);
            hi = std::max(hi, q);
          }
        if (!(gs * (hi - lo) <= std::max(1.0, opt.guide_edge_rel * g))) { fate(p, CandidateFate::kGuideEdge, g); continue; }
      }
      dlo = std::max(dlo, static_cast<int>(std::floor(g - opt.guide_radius_px)));
      dhi = std::min(dhi, static_cast<int>(std::ceil(g + opt.guide_radius_px)));
    }
    if (windowed) {
      g = window->centre(p.x, p.y);
      cur.guide = g;
      if (!std::isfinite(g)) { fate(p, CandidateFate::kNoGuide, NAN); continue; }
      dlo = std::max(dlo, static_cast<int>(std::floor(g - window->radius_px)));
      dhi = std::min(dhi, static_cast<int>(std::ceil(g + window->radius_px)));
    }
    if (dhi - dlo < 2) { fate(p, CandidateFate::kRangeEdge, NAN); continue; }
    if (windowed) right_row.load_span(p.y, p.x - dhi, p.x - dlo);
    const int nd = dhi - dlo + 1;
    cost[0].resize(nd);
    const uint8_t* okr = ok_r.ptr<uint8_t>(p.y);
    // Right pixels p.x - dhi .. p.x - dlo; cost[0][i] belongs to d = dlo + i.
    dots.resize(static_cast<size_t>(kParts) * nd);
    costs_along_row(dl.data(), right_row, n, okr, p.x - dhi, nd, dots.data(), cost[0].data());
    // "average": the second view's cost averaged in over the same depths (where the candidate
    // has one), so the search's best, score and uniqueness are the two pairs' together.
    if (second && average_second && second_view_curve(*second, *second_row, p, dlo, nd, second_scratch, &second_curve))
      average_second_view(second_curve, dlo, nd, cost[0].data());
    const SearchResult s = best_of(cost[0].data(), nd, opt.uniqueness_basin);
    const double score = 1.0 - s.cost;
    if (score < opt.min_score) { fate(p, CandidateFate::kScore, dlo + s.best); continue; }
    if (details) record_minima(cost[0].data(), nd, dlo, &cur);
    if (s.best == 0 || s.best == nd - 1) { fate(p, CandidateFate::kRangeEdge, dlo + s.best); continue; }
    const double uniq = s.second / std::max(s.cost, 1e-6);
    cur.score = score;
    cur.uniqueness = uniq;
    if (uniq < opt.uniqueness_ratio) { fate(p, CandidateFate::kUniqueness, dlo + s.best); continue; }
    // The ratio alone is fragile near cost 0 (a 0.02 vs 0.028 cost passes 1.4 on repeated
    // facades): the runner-up must also trail by an absolute similarity margin.
    if (s.second - s.cost < opt.min_margin) { fate(p, CandidateFate::kMargin, dlo + s.best); continue; }
    if (second && !average_second && second_view_curve(*second, *second_row, p, dlo, nd, second_scratch, &second_curve)) {
      // "agree": both pairs' own bests at one depth. A minimum that one baseline's geometry
      // produces (repeated structure along its epipolar direction) rarely recurs along the
      // other's; a candidate without a second view passes.
      const int b = static_cast<int>(std::min_element(second_curve.cost, second_curve.cost + second_curve.n) - second_curve.cost);
      const double d_second = second_curve.first_disparity(b + subpixel(second_curve.cost, second_curve.n, b));
      const double d_first = dlo + s.best + subpixel(cost[0].data(), nd, s.best);
      if (std::abs(d_second - d_first) > opt.second_view_tolerance_px) { fate(p, CandidateFate::kSecondView, dlo + s.best); continue; }
    }
    const int d1 = dlo + s.best;
    if (clip_check) {
      // A clipped (saturated) region has no structure of its own: its outline is where the
      // sensor ran out of range (glare, lamps, hot reflections), which the other modality does
      // not share. Such windows match on the outline at the wrong place.
      const double cl = box_fraction(sat_l, p.x, p.y, r), cr = box_fraction(sat_r, p.x - d1, p.y, r);
      if (cl > opt.max_clipped_fraction || cr > opt.max_clipped_fraction) { fate(p, CandidateFate::kClipped, d1); continue; }
    }
    double disparity = d1 + subpixel(cost[0].data(), nd, s.best);
    if (opt.subpixel_step > 0) {
      const FineResult f = fine_disparity(dl.data(), n, right_in, p.x, p.y, d1, opt.subpixel_step, fine_scratch);
      disparity = f.disparity;
      cur.fine_cost = f.cost;
      cur.curvature = f.curvature;
    } else {
      cur.curvature = s.best > 0 && s.best < nd - 1 ? cost[0][s.best - 1] - 2.0 * cost[0][s.best] + cost[0][s.best + 1] : NAN;
    }
    // A flat cost minimum fixes the disparity poorly (its sub-pixel position moves with small
    // cost changes): the cost must rise at least this fast around it.
    if (opt.min_curvature > 0 && !(cur.curvature >= opt.min_curvature)) {
      fate(p, CandidateFate::kCurvature, disparity);
      continue;
    }
    if (details) {
      const int xi = std::clamp(static_cast<int>(std::lround(p.x - disparity)), 0, W - 1);
      cur.tir_gradient = std::hypot(rgx.at<float>(p.y, xi), rgy.at<float>(p.y, xi));
      cur.tir_sat = box_fraction(sat_r, xi, p.y, r);
      cur.tir_dark = box_fraction(dark_r, xi, p.y, r);
    }

    // The thermal side must carry structure of its own: Fieldscale + CLAHE turns flat TIR into
    // noise, which a normalised descriptor turns into full-strength random vectors.
    const int xr = p.x - d1;
    if (!right_row.ok(xr) || right_row.energy(xr) < opt.min_energy || energy_left < opt.min_energy) {
      fate(p, CandidateFate::kEnergy, disparity);
      continue;
    }
    right_row.copy(xr, dr.data());

    // Centre check: the RGB edge the candidate sits on must exist in the TIR at the match, with
    // the same orientation modulo pi (a window can match on its surroundings while its centre
    // edge is RGB-only paint; such matches are imprecise).
    if (opt.min_tir_gradient > 0) {
      const int xi = static_cast<int>(std::lround(p.x - disparity));
      const float ax = gx.at<float>(p.y, p.x), ay = gy.at<float>(p.y, p.x);
      const float bx = rgx.at<float>(p.y, xi), by = rgy.at<float>(p.y, xi);
      const double na = ax * ax + ay * ay, nb = bx * bx + by * by;
      if (nb < tir_floor * tir_floor) { fate(p, CandidateFate::kTirCentre, disparity); continue; }
      // cos of the doubled angle difference: polarity-free orientation agreement.
      const double c2 = ((ax * ax - ay * ay) * (bx * bx - by * by) + 4.0 * ax * ay * bx * by) / std::max(na * nb, 1e-9);
      if (c2 < cos2_min) { fate(p, CandidateFate::kTirCentre, disparity); continue; }
    }

    // Depth-edge / mixed-window check: each half of the window must agree on the disparity.
    double split_dev = 0;
    if (split) {
      // The halves' costs over the whole range, only for the few candidates that get this far
      // (most fail the similarity or uniqueness check first).
      half_dots_along_row(dl.data(), right_row, lay, p.x - dhi, nd, dots.data());
      float half_norm2_left[kParts];
      lay.half_norm2(dl.data(), half_norm2_left);
      // Right pixel x0 + j belongs to d = dhi - j. Branch-free (a select per disparity), so the
      // loop vectorises; the costs are the same as with a branch, lane for lane.
      const int x0 = p.x - dhi;
      const float* energy_right = right_row.energy_row() + x0;
      const uint8_t* ok_right = okr + x0;
      for (int k = 1; k < kParts; ++k) {
        cost[k].resize(nd);
        float* ck = cost[k].data();
        const float nl = half_norm2_left[k];
        const float* nr = right_row.norm2_row(k) + x0;
        const float* dk = dots.data() + static_cast<size_t>(k) * nd;
        for (int j = 0; j < nd; ++j) {
          const float nn = nl * nr[j];
          const bool usable = ok_right[j] != 0 && energy_right[j] > 0 && nn > 1e-12f;
          ck[nd - 1 - j] = usable ? 1.f - dk[j] / std::sqrt(nn) : 1.f;
        }
      }
      // The disparity error a prior may carry grows with d (a 5% inverse-depth gate), so the
      // halves may disagree more at near range.
      const double split_tol = std::max(opt.split_tolerance_px, opt.split_rel * disparity);
      for (int k = 1; k < kParts; ++k) {
        const int b = static_cast<int>(std::min_element(cost[k].begin(), cost[k].end()) - cost[k].begin());
        split_dev = std::max(split_dev, std::abs(dlo + b + subpixel(cost[k].data(), nd, b) - disparity));
      }
      cur.split_dev = split_dev;
      if (split_dev > split_tol) { fate(p, CandidateFate::kSplit, disparity); continue; }
    }

    // Left-right consistency: search the left row for the right pixel's best match, refined
    // to sub-pixel like the forward match.
    int elo = std::max(dlo_all, r - xr), ehi = std::min(dhi_all, W - 1 - r - xr);
    if (std::isfinite(g)) {
      elo = std::max(elo, static_cast<int>(std::floor(g - g_radius)));
      ehi = std::min(ehi, static_cast<int>(std::ceil(g + g_radius)));
    }
    if (ehi < elo) { fate(p, CandidateFate::kLeftRight, disparity); continue; }
    const int ne = ehi - elo + 1;
    back.assign(ne, 1.f);
    dots.resize(std::max(dots.size(), static_cast<size_t>(ne)));
    if (windowed) left_row.load_span(p.y, xr + elo, xr + ehi);
    else left_row.load(p.y);
    dots_along_row(dr.data(), left_row, n, xr + elo, ne, dots.data());
    const uint8_t* okl = ok_l.ptr<uint8_t>(p.y);
    for (int d = elo; d <= ehi; ++d)
      if (okl[xr + d] && left_row.ok(xr + d)) back[d - elo] = 1.f - dots[d - elo];
    const int b2 = static_cast<int>(std::min_element(back.begin(), back.end()) - back.begin());
    const double d2 = elo + b2 + subpixel(back.data(), static_cast<int>(back.size()), b2);
    cur.lr_diff = std::abs(d2 - disparity);
    if (std::abs(d2 - disparity) > opt.lr_tolerance_px) { fate(p, CandidateFate::kLeftRight, disparity); continue; }

    RectifiedMatch m;
    m.disparity = disparity;
    m.left = Vec2(p.x, p.y);
    m.right = Vec2(p.x - m.disparity, p.y);
    m.score = score;
    m.uniqueness = uniq;
    out.push_back(m);
    out_centre.push_back(windowed ? g : NAN);
    fate(p, CandidateFate::kAccepted, disparity);
    if (trace) out_trace.push_back(trace->size() - 1);
  }
  if (opt.coarse_tolerance_px > 0 && !out.empty()) {
    // Coarse-scale confirmation: the same descriptor at half resolution sees twice the context,
    // which repeated facades and blotchy thermal ground rarely fool twice. Its best disparity
    // over the whole range must agree with the fine match. Further levels (coarse_levels) double
    // the context again, and the tolerance with it: a facade whose windows repeat with a period
    // of a few descriptor windows fools one level consistently, but not the level whose window
    // spans the facade's ends.
    const int levels = std::max(1, opt.coarse_levels);
    require(static_cast<int>(left_in.coarse.size()) >= levels && static_cast<int>(right_in.coarse.size()) >= levels,
            "match_prepared: the images were prepared without the coarse check's levels");
    std::vector<float> a(n), b(n), cc;
    for (int level = 1; level <= levels && !out.empty(); ++level) {
      const double sc = std::ldexp(1.0, level);                   // pixels of the full image per coarse pixel
      const double tol = opt.coarse_tolerance_px * sc / 2.0;       // 1x at level 1, 2x at level 2, ...
      const DenseDescriptor &Lc = *left_in.coarse[level - 1], &Rc = *right_in.coarse[level - 1];
      const Layout lay_c(Lc);
      DescriptorRow right_c(Rc, lay_c);
      const int rr = Lc.radius(), Wc = Lc.width();
      std::vector<RectifiedMatch> kept;
      std::vector<size_t> kept_trace;
      std::vector<double> kept_centre;
      for (size_t mi = 0; mi < out.size(); ++mi) {
        const RectifiedMatch& m = out[mi];
        auto reject = [&] { if (trace) (*trace)[out_trace[mi]].fate = CandidateFate::kCoarse; };
        const int xc = static_cast<int>(std::lround(m.left.x() / sc)), yc = static_cast<int>(std::lround(m.left.y() / sc));
        if (!Lc.valid(xc, yc)) { reject(); continue; }
        if (Lc.extract(xc, yc, a.data()) <= 0) { reject(); continue; }
        int lo = std::max(static_cast<int>(std::floor(d_min / sc)), xc - (Wc - 1 - rr));
        int hi = std::min(static_cast<int>(std::ceil(d_max / sc)), xc - rr);
        const bool in_window = std::isfinite(out_centre[mi]);
        if (in_window) {
          // A windowed search is checked on its window (plus the coarse pixel the rounding may cost).
          lo = std::max(lo, static_cast<int>(std::floor((out_centre[mi] - g_radius) / sc)) - 1);
          hi = std::min(hi, static_cast<int>(std::ceil((out_centre[mi] + g_radius) / sc)) + 1);
        }
        if (hi < lo) { reject(); continue; }
        if (in_window) right_c.load_span(yc, xc - hi, xc - lo);
        else right_c.load(yc);
        cc.assign(hi - lo + 1, 1.f);
        b.resize(std::max(b.size(), static_cast<size_t>(hi - lo + 1)));
        dots_along_row(a.data(), right_c, n, xc - hi, hi - lo + 1, b.data());  // b[j]: d = hi - j
        for (int d = lo; d <= hi; ++d) {
          const int xr = xc - d;
          const int xf = std::clamp(static_cast<int>(sc * xr), 0, W - 1), yf = std::clamp(static_cast<int>(sc * yc), 0, H - 1);
          if (ok_r.at<uint8_t>(yf, xf) && right_c.ok(xr)) cc[d - lo] = 1.f - b[hi - d];
        }
        const int bi = static_cast<int>(std::min_element(cc.begin(), cc.end()) - cc.begin());
        const double dc = sc * (lo + bi + subpixel(cc.data(), static_cast<int>(cc.size()), bi));
        const double diff = std::abs(dc - m.disparity);
        if (trace) {
          double& cd = (*trace)[out_trace[mi]].coarse_diff;  // worst level, in level-1 tolerance units
          cd = std::isfinite(cd) ? std::max(cd, diff * 2.0 / sc) : diff * 2.0 / sc;
        }
        if (diff <= tol) {
          kept.push_back(m);
          kept_centre.push_back(out_centre[mi]);
          if (trace) kept_trace.push_back(out_trace[mi]);
        } else {
          reject();
        }
      }
      out.swap(kept);
      out_trace.swap(kept_trace);
      out_centre.swap(kept_centre);
    }
  }
  if (opt.min_support > 0) {
    // Neighbour support: surfaces are mostly smooth, so a correct match has nearby matches at a
    // compatible disparity (allowing the disparity slope of slanted ground and walls); a
    // repeated-texture mismatch far off its neighbours' disparity stands alone.
    const double R2 = opt.support_radius_px * opt.support_radius_px;
    std::vector<RectifiedMatch> kept;
    // `out` runs in candidate order: the neighbours of a match lie in a band of rows around it.
    auto row_index = [&](double y) { return static_cast<size_t>(first_on_or_below_row(out.cbegin(), out.cend(), y) - out.cbegin()); };
    for (size_t i = 0; i < out.size(); ++i) {
      int support = 0;
      const size_t j_end = row_index(out[i].left.y() + opt.support_radius_px + 1);
      for (size_t j = row_index(out[i].left.y() - opt.support_radius_px); j < j_end && support < opt.min_support; ++j) {
        if (j == i) continue;
        const double dist2 = (out[i].left - out[j].left).squaredNorm();
        if (dist2 > R2) continue;
        if (std::abs(out[i].disparity - out[j].disparity) <= 1.0 + opt.support_slope * std::sqrt(dist2)) ++support;
      }
      if (trace) (*trace)[out_trace[i]].support = support;
      if (support >= opt.min_support) kept.push_back(out[i]);
      else if (trace) (*trace)[out_trace[i]].fate = CandidateFate::kSupport;
    }
    out.swap(kept);
  }
  return out;
}

namespace {

// The TIR-side search's options. The sensor checks follow the modality, not the side: the
// candidate floor is now the TIR's, the centre-edge check at the match the RGB's (with the RGB
// noise floor: a dark frame's noise must not pass as the RGB edge a thermal edge is matched to).
CpuMatcherOptions tir_side_options(const CpuMatcherOptions& opt) {
  CpuMatcherOptions o = opt;
  o.min_gradient = opt.tir_candidate_gradient;
  o.noise_snr_rgb = opt.noise_snr_tir;
  o.min_tir_gradient = opt.min_gradient;
  o.noise_snr_tir = opt.noise_snr_rgb;
  if (opt.tir_grid_cell_px > 0) o.grid_cell_px = opt.tir_grid_cell_px;
  return o;
}

// The TIR-side search on prepared images: mirroring both rectified images turns
// x_tir = x_rgb - d into x'_rgb = x'_tir - d, so the same search with the roles swapped picks its
// candidates on TIR edges: those are mostly shape and material boundaries, which the RGB image
// shares more often than its own texture.
// `left_mirrored` / `right_mirrored`: the mirrored() views of the RGB and TIR images.
std::vector<RectifiedMatch> match_prepared_tir_side(const PreparedImage& left_mirrored, const PreparedImage& right_mirrored, double d_min,
                                                    double d_max, const CpuMatcherOptions& opt, int* candidates,
                                                    std::vector<CandidateTrace>* trace, TraceDetail detail,
                                                    const CandidateWindow* window = nullptr) {
  const CpuMatcherOptions o = tir_side_options(opt);
  const double W1 = left_mirrored.image.cols - 1;
  // A window given in TIR pixels, looked up at the mirrored candidate's TIR pixel.
  CandidateWindow mirrored_window;
  if (window) {
    mirrored_window.radius_px = window->radius_px;
    mirrored_window.candidates = window->candidates;  // already the mirrored TIR image's
    if (window->centre) mirrored_window.centre = [&](int x, int y) { return window->centre(static_cast<int>(W1) - x, y); };
  }
  auto rev = match_prepared(right_mirrored, left_mirrored, d_min, d_max, o, candidates, trace, detail,
                            window ? &mirrored_window : nullptr);
  for (auto& m : rev) {
    m.tir_side = true;
    m.right = Vec2(W1 - m.left.x(), m.left.y());
    m.left = Vec2(m.right.x() + m.disparity, m.right.y());
  }
  if (trace)
    for (auto& t : *trace) t.left = Vec2(W1 - t.left.x(), t.left.y());  // the TIR candidate, in the TIR image
  return rev;
}

// Matches (position in the left or, by_right, the right image, and disparity) sorted into a
// dense grid of `cell`-px buckets over a w x h image: the neighbours of a point in a few
// contiguous ranges. Holds copies, so the source vector may grow.
class MatchGrid {
 public:
  struct Entry {
    Vec2 p;
    double disparity;
  };
  MatchGrid(const std::vector<RectifiedMatch>& matches, bool by_right, double cell, int w, int h)
      : cell_(cell), nx_(std::max(1, static_cast<int>(std::ceil(w / cell)))), ny_(std::max(1, static_cast<int>(std::ceil(h / cell)))),
        start_(static_cast<size_t>(nx_) * ny_ + 1, 0) {
    std::vector<int> bucket_of(matches.size());
    for (size_t i = 0; i < matches.size(); ++i) {
      const Vec2& q = by_right ? matches[i].right : matches[i].left;
      bucket_of[i] = index(bucket(q.x(), nx_), bucket(q.y(), ny_));
      ++start_[bucket_of[i] + 1];
    }
    for (size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    entries_.resize(matches.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < matches.size(); ++i)
      entries_[fill[bucket_of[i]]++] = {by_right ? matches[i].right : matches[i].left, matches[i].disparity};
  }
  /// Calls f(entry, squared distance) for every match within `radius` of q.
  template <class F>
  void near(const Vec2& q, double radius, F&& f) const {
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    const int bx = bucket(q.x(), nx_), by = bucket(q.y(), ny_);
    const double r2 = radius * radius;
    for (int j = std::max(0, by - reach); j <= std::min(ny_ - 1, by + reach); ++j) {
      const int i0 = std::max(0, bx - reach), i1 = std::min(nx_ - 1, bx + reach);
      for (int k = start_[index(i0, j)]; k < start_[index(i1, j) + 1]; ++k) {
        const double dist2 = (entries_[k].p - q).squaredNorm();
        if (dist2 <= r2) f(entries_[k], dist2);
      }
    }
  }

 private:
  int bucket(double v, int n) const { return std::clamp(static_cast<int>(std::floor(v / cell_)), 0, n - 1); }
  int index(int i, int j) const { return j * nx_ + i; }
  double cell_;
  int nx_, ny_;
  std::vector<int> start_;  // bucket b's entries: [start_[b], start_[b + 1])
  std::vector<Entry> entries_;
};

// A TIR-side match closer than 2 px (in the RGB image) to a match already kept is the same
// point found from the other side.
bool same_point_in(const MatchGrid& kept, const Vec2& q) {
  bool same = false;
  kept.near(q, 2.0, [&](const MatchGrid::Entry&, double dist2) { same = same || dist2 < 4.0; });
  return same;
}

// The disparity the accepted matches around q (positions in the grid's image) agree on: their
// median when at least grow_min_neighbours lie within grow_radius_px and all of them within
// grow_window_px of it; NaN otherwise, and when a match already sits within 2 px of q.
double predicted_disparity(const MatchGrid& grid, const Vec2& q, const CpuMatcherOptions& opt, std::vector<double>& scratch) {
  scratch.clear();
  bool taken = false;
  grid.near(q, opt.grow_radius_px, [&](const MatchGrid::Entry& e, double dist2) {
    scratch.push_back(e.disparity);
    taken = taken || dist2 < 4.0;
  });
  if (taken || static_cast<int>(scratch.size()) < opt.grow_min_neighbours) return NAN;
  std::nth_element(scratch.begin(), scratch.begin() + scratch.size() / 2, scratch.end());
  const double median = scratch[scratch.size() / 2];
  for (double d : scratch)
    if (std::abs(d - median) > opt.grow_window_px) return NAN;
  return median;
}

// One side's searches of a growing round: the candidates with a predicted disparity, at most
// `cap` of them (a compute bound for dense texture: unbounded, the synthetic stress pair would
// grow 8000 matches at some 20 us each; the generated pairs stay below it), with their
// predictions keyed by the pixel the window is asked at. When bounded, the candidates are
// visited in a stride order coprime with their count, so the sample spreads over the image and
// the cost of predicting is bounded too; the searches then run in row order.
struct GrowPlan {
  std::vector<cv::Point> candidates;
  std::unordered_map<int64_t, double> centre;
  double centre_at(int x, int y) const {
    const auto it = centre.find(key(x, y));
    return it == centre.end() ? NAN : it->second;
  }
  static int64_t key(int x, int y) { return (static_cast<int64_t>(x) << 32) ^ static_cast<uint32_t>(y); }
};

template <class Asked, class Predict>
GrowPlan plan_round(const std::vector<cv::Point>& candidates, int cap, Asked&& asked_at, Predict&& predict) {
  const size_t n = candidates.size();
  size_t stride = 1;
  if (cap > 0 && n > static_cast<size_t>(cap)) {
    stride = std::max<size_t>(1, static_cast<size_t>(0.618034 * n));
    while (std::gcd(stride, n) != 1) ++stride;
  }
  std::vector<size_t> chosen;
  GrowPlan plan;
  for (size_t k = 0, i = 0; k < n && (cap <= 0 || chosen.size() < static_cast<size_t>(cap)); ++k, i = (i + stride) % n) {
    const cv::Point q = asked_at(candidates[i]);
    const double g = predict(Vec2(q.x, q.y));
    if (!std::isfinite(g)) continue;
    chosen.push_back(i);
    plan.centre[GrowPlan::key(q.x, q.y)] = g;
  }
  std::sort(chosen.begin(), chosen.end());
  plan.candidates.reserve(chosen.size());
  for (size_t i : chosen) plan.candidates.push_back(candidates[i]);
  return plan;
}

// Growing: the candidates of both sides that found no match are searched again, only within
// grow_window_px of the disparity their accepted neighbours agree on, with the uniqueness ratio
// taken inside that window (the rival minima a full-range search sees on repeated structure lie
// outside it). Each further round grows from the matches of the round before.
// `left_mirrored` / `right_mirrored`: the images' mirrored() views (the TIR side's search), or
// null when opt.tir_candidates is off; `rgb_candidates` / `tir_candidates`: select_candidates of
// `left` and, with the TIR side's options, of `right_mirrored`.
void grow_matches(const PreparedImage& left, const PreparedImage& right, const PreparedImage* left_mirrored,
                  const PreparedImage* right_mirrored, double d_min, double d_max, const CpuMatcherOptions& opt,
                  const std::vector<cv::Point>& rgb_candidates, const std::vector<cv::Point>& tir_candidates,
                  const SecondView* second, std::vector<RectifiedMatch>* out) {
  CpuMatcherOptions o = opt;
  o.uniqueness_ratio = opt.grow_uniqueness;
  o.guide_level = 0;
  o.min_support = 0;  // the window's neighbours are its support
  // A candidate's prediction only changes when a match was added near it in the last round, so
  // only those are searched again.
  std::vector<RectifiedMatch> fresh;  // what the round before added (before the first: every match is new)
  std::vector<double> scratch;
  const int W = left.image.cols, H = left.image.rows;
  for (int round = 0; round < opt.grow_rounds && !out->empty() && (round == 0 || !fresh.empty()); ++round) {
    const double R = opt.grow_radius_px;
    const MatchGrid by_left(*out, false, R, W, H), by_right(*out, true, R, W, H);
    const MatchGrid fresh_left(fresh, false, R, W, H), fresh_right(fresh, true, R, W, H);
    auto centre = [&](const MatchGrid& all, const MatchGrid& recent, const Vec2& q) {
      bool changed = round == 0;
      if (!changed) recent.near(q, R, [&](const MatchGrid::Entry&, double) { changed = true; });
      return changed ? predicted_disparity(all, q, opt, scratch) : NAN;
    };
    const GrowPlan rgb_plan = plan_round(rgb_candidates, opt.grow_max_searches, [&](const cv::Point& c) { return c; },
                                         [&](const Vec2& q) { return centre(by_left, fresh_left, q); });
    CandidateWindow rgb_window{[&](int x, int y) { return rgb_plan.centre_at(x, y); }, opt.grow_window_px, &rgb_plan.candidates};
    auto grown = match_prepared(left, right, d_min, d_max, o, nullptr, nullptr, TraceDetail::kFates, &rgb_window, second);
    if (opt.tir_candidates) {
      // The TIR-side candidates are pixels of the mirrored TIR image; the window is asked in TIR pixels.
      const int W1 = W - 1;
      const GrowPlan tir_plan = plan_round(tir_candidates, opt.grow_max_searches, [&](const cv::Point& c) { return cv::Point(W1 - c.x, c.y); },
                                           [&](const Vec2& q) { return centre(by_right, fresh_right, q); });
      CandidateWindow tir_window{[&](int x, int y) { return tir_plan.centre_at(x, y); }, opt.grow_window_px, &tir_plan.candidates};
      const auto tir =
          match_prepared_tir_side(*left_mirrored, *right_mirrored, d_min, d_max, o, nullptr, nullptr, TraceDetail::kFates, &tir_window);
      const MatchGrid grown_rgb(grown, false, 4.0, W, H);
      for (const auto& m : tir)
        if (!same_point_in(grown_rgb, m.left) && !same_point_in(by_left, m.left)) grown.push_back(m);
    }
    for (auto& m : grown) m.grown = true;
    out->insert(out->end(), grown.begin(), grown.end());
    fresh.swap(grown);
  }
}

}  // namespace

std::vector<RectifiedMatch> match_rectified_both_sides(const cv::Mat& left_image, const cv::Mat& right_image, double d_min, double d_max,
                                                       const CpuMatcherOptions& opt, int* candidates, const cv::Mat& valid_left,
                                                       const cv::Mat& valid_right, std::vector<CandidateTrace>* trace,
                                                       std::vector<CandidateTrace>* tir_trace, TraceDetail detail) {
  // Each image is prepared once; the TIR side uses their mirrored views.
  return match_prepared_both_sides(prepare_image(left_image, valid_left, opt), prepare_image(right_image, valid_right, opt), d_min,
                                   d_max, opt, candidates, trace, tir_trace, detail);
}

std::vector<RectifiedMatch> match_prepared_both_sides(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max,
                                                      const CpuMatcherOptions& opt, int* candidates, std::vector<CandidateTrace>* trace,
                                                      std::vector<CandidateTrace>* tir_trace, TraceDetail detail,
                                                      const SecondView* second) {
  // Each side's candidates once (growing searches them again unless it has a grid of its own).
  const std::vector<cv::Point> rgb_candidates = select_candidates(left, opt);
  const CandidateWindow rgb_list{{}, 0.0, &rgb_candidates};
  auto out = match_prepared(left, right, d_min, d_max, opt, candidates, trace, detail, &rgb_list, second);
  // Growing, on the first pass's candidates or on its own grid; the mirrored views are null
  // without the TIR side.
  auto grow = [&](const PreparedImage* left_mirrored, const PreparedImage* right_mirrored, const std::vector<cv::Point>& tir_first) {
    if (opt.grow_rounds <= 0) return;
    if (opt.grow_grid_cell_px <= 0) {
      grow_matches(left, right, left_mirrored, right_mirrored, d_min, d_max, opt, rgb_candidates, tir_first, second, &out);
      return;
    }
    CpuMatcherOptions g = opt;
    g.grid_cell_px = g.tir_grid_cell_px = opt.grow_grid_cell_px;
    grow_matches(left, right, left_mirrored, right_mirrored, d_min, d_max, opt, select_candidates(left, g),
                 right_mirrored ? select_candidates(*right_mirrored, tir_side_options(g)) : std::vector<cv::Point>{}, second, &out);
  };
  if (!opt.tir_candidates) {
    grow(nullptr, nullptr, {});
    return out;
  }
  int tir_candidates = 0;
  const PreparedImage left_mirrored = left.mirrored(), right_mirrored = right.mirrored();
  const std::vector<cv::Point> tir_side_candidates = select_candidates(right_mirrored, tir_side_options(opt));
  const CandidateWindow tir_list{{}, 0.0, &tir_side_candidates};
  const auto rev =
      match_prepared_tir_side(left_mirrored, right_mirrored, d_min, d_max, opt, &tir_candidates, tir_trace, detail, &tir_list);
  if (candidates) *candidates += tir_candidates;
  const MatchGrid rgb_side(out, false, 4.0, left.image.cols, left.image.rows);
  for (const auto& m : rev)
    if (!same_point_in(rgb_side, m.left)) out.push_back(m);
  grow(&left_mirrored, &right_mirrored, tir_side_candidates);
  return out;
}

cv::Mat CpuMatcher::destriped(const cv::Mat& tir) const {
  if (options_.destripe_px <= 0) return tir;
  // Column fixed-pattern noise survives Fieldscale and is a periodic texture that matches RGB
  // edges at a wrong disparity. Into a new buffer: `tir` shares the caller's image.
  cv::Mat out;
  thermal::remove_column_pattern(tir, options_.destripe_px).convertTo(out, CV_8U);
  return out;
}

RectifiedPair CpuMatcher::rectify(const MatchRequest& req, const PairGeometry& g) const {
  const StereoRectifier& rect = g.rectifier;
  require(!req.rgb_grey.empty() && !req.tir_8u.empty(), "match request " + std::to_string(req.keyframe_id) + " has an empty image");
  RectifiedPair p;
  p.left = rect.rectify_left(req.rgb_grey);
  p.right = rect.rectify_right(destriped(req.tir_8u));
  const double zmin = options_.min_depth_m > 0 ? options_.min_depth_m : g.min_depth_m;
  const double zmax = options_.max_depth_m > 0 ? options_.max_depth_m : g.max_depth_m;
  require(zmin > 0 && zmax > zmin, "invalid matcher depth range", {"", 0, "min_depth_m/max_depth_m"});
  // d = f B / z; one pixel of slack on each side so the sub-pixel fit has both neighbours.
  p.d_min = std::max(0.0, rect.fb() / zmax - 1.0);
  p.d_max = rect.fb() / zmin + 1.0;
  return p;
}

std::optional<SecondView> CpuMatcher::second_view(const MatchRequest& req, const PairGeometry& g) const {
  if (!options_.uses_second_view() || !g.second || req.second_8u.empty()) return std::nullopt;
  const StereoRectifier& rb = *g.second;
  SecondView v = SecondView::between(g.rectifier, rb);
  v.left = std::make_shared<const PreparedImage>(prepare_image(rb.rectify_left(req.rgb_grey), rb.valid_left(), options_));
  // A thermal second camera's column pattern is removed as cam3's; an RGB one's frame is used as it is.
  const cv::Mat second = rb.right().modality == Modality::kThermal ? destriped(req.second_8u) : req.second_8u;
  v.right = std::make_shared<const PreparedImage>(prepare_image(rb.rectify_right(second), rb.valid_right(), options_));
  return v;
}

PreparedPair CpuMatcher::prepare(const MatchRequest& req, const PairGeometry& g) const {
  PreparedPair p;
  p.rectified = rectify(req, g);
  p.left = prepare_image(p.rectified.left, g.rectifier.valid_left(), options_);
  p.right = prepare_image(p.rectified.right, g.rectifier.valid_right(), options_);
  p.second = second_view(req, g);
  return p;
}

MatchSet CpuMatcher::match_traced(const MatchRequest& req, const PairGeometry& g, std::vector<CandidateTrace>* trace,
                                  std::vector<CandidateTrace>* tir_trace) const {
  MatchSet set = match_traced(prepare(req, g), g, trace, tir_trace);
  set.keyframe_id = req.keyframe_id;
  set.t_ns = req.t_ns;
  return set;
}

MatchSet CpuMatcher::match_traced(const PreparedPair& pair, const PairGeometry& g, std::vector<CandidateTrace>* trace,
                                  std::vector<CandidateTrace>* tir_trace_out) const {
  const StereoRectifier& rect = g.rectifier;
  MatchSet set;
  // The trace is kept even when the caller wants none: its fate counts are the matcher's own
  // rejection histogram (MatchSet::candidate_fates), a few kB per pair.
  std::vector<CandidateTrace> local;
  std::vector<CandidateTrace>* tr = trace ? trace : &local;
  std::vector<CandidateTrace> tir_local;
  std::vector<CandidateTrace>& tir_trace = tir_trace_out ? *tir_trace_out : tir_local;
  const TraceDetail detail = trace || tir_trace_out ? TraceDetail::kFull : TraceDetail::kFates;
  const auto rm = match_prepared_both_sides(pair.left, pair.right, pair.rectified.d_min, pair.rectified.d_max, options_,
                                            &set.candidates, tr, &tir_trace, detail, pair.second ? &*pair.second : nullptr);
  for (const auto& t : *tr) ++set.candidate_fates[candidate_fate_name(t.fate)];
  for (const auto& t : tir_trace) {
    ++set.tir_side_fates[candidate_fate_name(t.fate)];
    ++set.candidate_fates[candidate_fate_name(t.fate)];
  }
  set.matches.reserve(rm.size());
  for (const auto& m : rm) {
    Correspondence c;
    if (!rect.rect_to_left(m.left, &c.uv_rgb) || !rect.rect_to_right(m.right, &c.uv_tir)) continue;
    // Both must land inside their raw images; rectification borders are black.
    if (!rect.left().model.in_image(c.uv_rgb) || !rect.right().model.in_image(c.uv_tir)) continue;
    c.score = m.score;
    c.uniqueness = m.uniqueness;
    c.tir_side = m.tir_side;
    c.grown = m.grown;
    set.grown += m.grown;
    set.matches.push_back(c);
  }
  return set;
}

}  // namespace vti::matching
