// The gates that look at the set of matches the candidate gates accepted: a coarser pyramid
// level's opinion and the neighbours' support.
#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/matching/candidate_search.hpp"

namespace vti::matching::detail {

namespace {

// The best disparity of the coarse descriptor `a` (pixel (xc, yc) of the level, `sc` full-image
// pixels per coarse pixel) over [lo, hi], in full-image pixels.
VTI_INLINE_INTO_CLONES double coarse_best(const float* a, DescriptorRow& right_c, int n, const cv::Mat& ok_r, int xc, int yc, int lo, int hi, double sc,
                   std::vector<float>& b, std::vector<float>& cc) {
  const int W = ok_r.cols, H = ok_r.rows;
  cc.assign(hi - lo + 1, 1.f);
  b.resize(std::max(b.size(), static_cast<size_t>(hi - lo + 1)));
  dots_along_row(a, right_c, n, xc - hi, hi - lo + 1, b.data());  // b[j]: d = hi - j
  for (int d = lo; d <= hi; ++d) {
    const int xr = xc - d;
    const int xf = std::clamp(static_cast<int>(sc * xr), 0, W - 1), yf = std::clamp(static_cast<int>(sc * yc), 0, H - 1);
    if (ok_r.at<uint8_t>(yf, xf) && right_c.ok(xr)) cc[d - lo] = 1.f - b[hi - d];
  }
  const int bi = static_cast<int>(std::min_element(cc.begin(), cc.end()) - cc.begin());
  return sc * (lo + bi + subpixel(cc.data(), static_cast<int>(cc.size()), bi));
}

// One level of the coarse gate: keeps the matches whose best disparity there lies within `tol`.
VTI_INLINE_INTO_CLONES void coarse_level(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max, int level, double tol,
                  double window_radius, std::vector<AcceptedMatch>* accepted, std::vector<CandidateTrace>* trace) {
  const double sc = std::ldexp(1.0, level);  // pixels of the full image per coarse pixel
  const DenseDescriptor &Lc = *left.coarse[level - 1], &Rc = *right.coarse[level - 1];
  const Layout lay_c(Lc);
  DescriptorRow right_c(Rc, lay_c);
  const int n = Lc.size(), rr = Lc.radius(), Wc = Lc.width();
  std::vector<float> a(n), b(n), cc;
  std::vector<AcceptedMatch> kept;
  for (const AcceptedMatch& am : *accepted) {
    const RectifiedMatch& m = am.match;
    auto reject = [&] { if (trace) (*trace)[am.trace_index].fate = CandidateFate::kCoarse; };
    const int xc = static_cast<int>(std::lround(m.left.x() / sc)), yc = static_cast<int>(std::lround(m.left.y() / sc));
    if (!Lc.valid(xc, yc) || Lc.extract(xc, yc, a.data()) <= 0) { reject(); continue; }
    int lo = std::max(static_cast<int>(std::floor(d_min / sc)), xc - (Wc - 1 - rr));
    int hi = std::min(static_cast<int>(std::ceil(d_max / sc)), xc - rr);
    const bool in_window = std::isfinite(am.window_centre);
    if (in_window) {
      // A windowed search is checked on its window (plus the coarse pixel the rounding may cost).
      lo = std::max(lo, static_cast<int>(std::floor((am.window_centre - window_radius) / sc)) - 1);
      hi = std::min(hi, static_cast<int>(std::ceil((am.window_centre + window_radius) / sc)) + 1);
    }
    if (hi < lo) { reject(); continue; }
    if (in_window) right_c.load_span(yc, xc - hi, xc - lo);
    else right_c.load(yc);
    const double diff = std::abs(coarse_best(a.data(), right_c, n, right.inner, xc, yc, lo, hi, sc, b, cc) - m.disparity);
    if (trace) {
      double& cd = (*trace)[am.trace_index].coarse_diff;  // worst level, in level-1 tolerance units
      cd = std::isfinite(cd) ? std::max(cd, diff * 2.0 / sc) : diff * 2.0 / sc;
    }
    if (diff <= tol) kept.push_back(am);
    else reject();
  }
  accepted->swap(kept);
}

}  // namespace

// Coarse-scale confirmation: the same descriptor at half resolution sees twice the context,
// which repeated facades and blotchy thermal ground rarely fool twice. Further levels double
// the context again, and the tolerance with it.
VTI_SIMD_CLONES void coarse_gate(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max, const CpuMatcherOptions& opt,
                 double window_radius, std::vector<AcceptedMatch>* accepted, std::vector<CandidateTrace>* trace) {
  const int levels = std::max(1, opt.coarse_levels);
  require(static_cast<int>(left.coarse.size()) >= levels && static_cast<int>(right.coarse.size()) >= levels,
          "match_prepared: the images were prepared without the coarse check's levels");
  for (int level = 1; level <= levels && !accepted->empty(); ++level) {
    const double tol = opt.coarse_tolerance_px * std::ldexp(1.0, level) / 2.0;  // 1x at level 1, 2x at level 2, ...
    coarse_level(left, right, d_min, d_max, level, tol, window_radius, accepted, trace);
  }
}

// Neighbour support: surfaces are mostly smooth, so a correct match has nearby matches at a
// compatible disparity (allowing the disparity slope of slanted ground and walls); a
// repeated-texture mismatch far off its neighbours' disparity stands alone.
void support_gate(const CpuMatcherOptions& opt, std::vector<AcceptedMatch>* accepted, std::vector<CandidateTrace>* trace) {
  const std::vector<AcceptedMatch>& all = *accepted;
  const double R2 = opt.support_radius_px * opt.support_radius_px;
  // The matches run in candidate order: the neighbours of a match lie in a band of rows around it.
  auto row_index = [&](double y) {
    return static_cast<size_t>(
        std::lower_bound(all.begin(), all.end(), y, [](const AcceptedMatch& a, double v) { return a.match.left.y() < v; }) -
        all.begin());
  };
  std::vector<AcceptedMatch> kept;
  for (size_t i = 0; i < all.size(); ++i) {
    const RectifiedMatch& mi = all[i].match;
    int support = 0;
    const size_t j_end = row_index(mi.left.y() + opt.support_radius_px + 1);
    for (size_t j = row_index(mi.left.y() - opt.support_radius_px); j < j_end && support < opt.min_support; ++j) {
      if (j == i) continue;
      const double dist2 = (mi.left - all[j].match.left).squaredNorm();
      if (dist2 > R2) continue;
      if (std::abs(mi.disparity - all[j].match.disparity) <= 1.0 + opt.support_slope * std::sqrt(dist2)) ++support;
    }
    if (trace) (*trace)[all[i].trace_index].support = support;
    if (support >= opt.min_support) kept.push_back(all[i]);
    else if (trace) (*trace)[all[i].trace_index].fate = CandidateFate::kSupport;
  }
  accepted->swap(kept);
}

}  // namespace vti::matching::detail
