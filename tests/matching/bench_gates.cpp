// bench_matcher gates / costs: every candidate of the matcher against the ground truth.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/latency_stats.hpp"
#include "core/io/image_io.hpp"
#include "tests/matching/bench_support.hpp"
#include "core/matching/cpu_matcher.hpp"
#include "eval/matching/rectified_gt.hpp"

namespace vti::matching::bench {

namespace {

/// A generated sequence's pairs with GT, walked with the configured matcher: what gates and costs
/// both set up.
class GtWalk {
 public:
  GtWalk(const std::string& seq, const MatchingOptions& mo, bool tir_candidates)
      : ds_(io::Dataset::open(seq)), pairs_(gt_pairs(ds_, mo)), g_(make_pair_geometry(ds_.calibration(), mo)),
        T_r_l_(g_.rectifier.T_l_r().inverse()), co_(matcher_options(mo, tir_candidates)), matcher_(co_), fs_(mo.fieldscale),
        min_d_(mo.triangulation.sigma_disparity_px / std::max(mo.triangulation.max_rel_sigma, 1e-9)) {}

  /// One pair as the matcher saw it, with its GT depth and the prepared rectified images (kept
  /// for the GT similarity).
  struct Pair {
    cv::Mat depth;
    PreparedPair prepared;
    std::vector<CandidateTrace> trace, tir_trace;  // full detail
  };
  Pair load(size_t k) {
    Pair p;
    p.depth = io::read_exr_depth(pairs_[k].depth.path);
    p.prepared = matcher_.prepare(read_request(pairs_[k], fs_), g_);
    matcher_.match_traced(p.prepared, g_, &p.trace, co_.tir_candidates ? &p.tir_trace : nullptr);
    return p;
  }
  /// The GT disparity of a rectified-left pixel; NaN without GT.
  double gt_disparity(const Pair& p, const Vec2& rect_left) const {
    Vec2 uv, rr;
    return gt_rectified_match(rectifier(), T_r_l_, p.depth, rect_left, -1.0, &uv, &rr) ? rect_left.x() - rr.x() : NAN;
  }
  cv::Mat gt_disparity_map(const Pair& p) const {
    return matching::gt_disparity_map(rectifier(), T_r_l_, p.depth, p.prepared.rectified.left.size());
  }

  size_t size() const { return pairs_.size(); }
  const StereoRectifier& rectifier() const { return g_.rectifier; }
  const CpuMatcherOptions& options() const { return co_; }
  /// The precision gate's disparity floor: sigma_disparity / max_rel_sigma.
  double min_disparity() const { return min_d_; }

 private:
  static CpuMatcherOptions matcher_options(const MatchingOptions& mo, bool tir_candidates) {
    CpuMatcherOptions co = mo.cpu;
    co.tir_candidates = co.tir_candidates && tir_candidates;
    return co;
  }
  io::Dataset ds_;
  std::vector<GtPair> pairs_;
  PairGeometry g_;
  SE3 T_r_l_;
  CpuMatcherOptions co_;
  CpuMatcher matcher_;
  thermal::Fieldscale fs_;  // the TIR camera's stream
  double min_d_;
};

/// One side's candidates against the GT, per fate: the `gates` table.
struct GateCounts {
  explicit GateCounts(int nf) : total(nf), nogt(nf), right(nf), near(nf), near_right(nf), gt_similar(nf) {}
  std::vector<long> total, nogt, right, near, near_right, gt_similar;
  long prior_band[4][3] = {};  // GT d band x (inlier, wrong by < 2 px, gross)
  void print(const char* side, double min_d, double min_score) const {
    std::printf("  %s side: fate, candidates, no GT, right (<5%% of d_gt), GT d >= %.1f px, of those right, "
                "similarity at the GT >= %.2f\n", side, min_d, min_score);
    for (size_t f = 0; f < total.size(); ++f)
      std::printf("  %-14s %7ld %7ld %7ld %7ld %7ld %7ld\n", candidate_fate_name(static_cast<CandidateFate>(f)), total[f],
                  nogt[f], right[f], near[f], near_right[f], gt_similar[f]);
    const char* bands[] = {"[10,15)", "[15,20)", "[20,30)", ">=30"};
    for (int b = 0; b < 4; ++b)
      std::printf("  priors GT d %-8s inlier %6ld  wrong<2px %6ld  gross %6ld\n", bands[b], prior_band[b][0], prior_band[b][1],
                  prior_band[b][2]);
  }
};

}  // namespace

int run_gates(const std::string& seq, int every, const MatchingOptions& mo, const std::string& csv_path) {
  GtWalk walk(seq, mo, true);
  const CpuMatcherOptions& co = walk.options();
  const int nf = static_cast<int>(CandidateFate::kCount);
  GateCounts rgb_side(nf), tir_side(nf);
  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv) std::fprintf(csv, "pair,x,y,fate,d,d_gt,score,uniqueness,split_dev,lr_diff,coarse_diff,gradient,support,window_centre,tir_grad,rgb_grad,curv,fine_cost,noise_l,noise_r,rgb_sat,tir_sat,rgb_dark,tir_dark,side,score_gt,m1,s1,m2,s2,m3,s3,m4,s4\n");
  const double min_d = walk.min_disparity();
  // Per pair, both sides: candidates whose best is right at a disparity the precision gate keeps
  // (what a perfect filter could keep), and the accepted ones there.
  std::vector<double> right_per_pair, accepted_per_pair;
  for (size_t k = 0; k < walk.size(); k += std::max(1, every)) {
    const GtWalk::Pair pair = walk.load(k);
    const RectifiedPair& rp = pair.prepared.rectified;
    const cv::Mat dmap = pair.tir_trace.empty() ? cv::Mat() : walk.gt_disparity_map(pair);
    right_per_pair.push_back(0);
    accepted_per_pair.push_back(0);
    for (int side = 0; side < 2; ++side) {
      GateCounts& c = side == 0 ? rgb_side : tir_side;
      for (const auto& t : side == 0 ? pair.trace : pair.tir_trace) {
        const int f = static_cast<int>(t.fate);
        ++c.total[f];
        // The candidate's GT disparity; side 0: t.left is the RGB pixel, side 1: the TIR pixel.
        const double dgt = side == 0 ? walk.gt_disparity(pair, t.left)
                                     : gt_disparity_of_right_pixel(dmap, t.left.x(), static_cast<int>(t.left.y()), rp.d_min, rp.d_max);
        if (!std::isfinite(dgt)) {
          ++c.nogt[f];
          continue;
        }
        const int y = static_cast<int>(t.left.y());
        const double x_l = side == 0 ? t.left.x() : t.left.x() + dgt, x_r = x_l - dgt;
        const double score_gt = similarity_at(pair.prepared.left, pair.prepared.right, x_l, x_r, y);
        c.gt_similar[f] += score_gt >= co.min_score;
        const bool is_right = std::isfinite(t.disparity) && std::abs(t.disparity - dgt) < 0.05 * dgt;
        c.right[f] += is_right;
        if (dgt >= min_d) {
          ++c.near[f];
          c.near_right[f] += is_right;
          right_per_pair.back() += is_right;
          accepted_per_pair.back() += t.fate == CandidateFate::kAccepted;
        }
        if (csv && std::isfinite(t.score)) {
          std::fprintf(csv, "%zu,%.1f,%.1f,%d,%.3f,%.3f,%.4f,%.3f,%.3f,%.3f,%.3f,%.2f,%d,%.3f,%.2f,%.2f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.4f",
                       k, t.left.x(), t.left.y(), f, t.disparity, dgt, t.score, t.uniqueness, t.split_dev, t.lr_diff,
                       t.coarse_diff, t.gradient, t.support, t.window_centre, t.tir_gradient, t.rgb_gradient, t.curvature, t.fine_cost,
                       t.noise_left, t.noise_right, t.rgb_sat, t.tir_sat, t.rgb_dark, t.tir_dark, side, score_gt);
          for (int m = 0; m < CandidateTrace::kTraceMinima; ++m) std::fprintf(csv, ",%.0f,%.4f", t.minima_d[m], t.minima_score[m]);
          std::fprintf(csv, "\n");
        }
        if (t.fate == CandidateFate::kAccepted && t.disparity >= min_d) {
          // Accepted and past the precision gate: a prior. Its error by GT disparity band.
          const int band = dgt < 15 ? 0 : dgt < 20 ? 1 : dgt < 30 ? 2 : 3;
          const double e = std::abs(t.disparity - dgt);
          ++c.prior_band[band][e < 0.05 * dgt ? 0 : e < 2.0 ? 1 : 2];
        }
      }
    }
  }
  std::printf("gates %s every %d (%zu pairs)\n", seq.c_str(), every, right_per_pair.size());
  rgb_side.print("RGB", min_d, co.min_score);
  if (co.tir_candidates) tir_side.print("TIR", min_d, co.min_score);
  if (!right_per_pair.empty()) {
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    };
    std::printf("  per pair, both sides, GT d >= %.1f px: search's best right median %.1f (min %.0f, max %.0f); accepted median %.1f\n",
                min_d, median(right_per_pair), *std::min_element(right_per_pair.begin(), right_per_pair.end()),
                *std::max_element(right_per_pair.begin(), right_per_pair.end()), median(accepted_per_pair));
  }
  if (csv) std::fclose(csv);
  return 0;
}

namespace {

/// The search's best over [dlo, dhi] of a similarity curve, and the uniqueness ratio of its cost
/// 1 - s against the runner-up at least 2 px away (the matcher's rule).
struct CurveBest {
  int d = -1;
  double score = NAN, uniqueness = NAN;
};
CurveBest best_of_curve(const std::vector<double>& sim, int dlo) {
  CurveBest b;
  int ib = -1;
  for (size_t i = 0; i < sim.size(); ++i)
    if (std::isfinite(sim[i]) && (ib < 0 || sim[i] > sim[ib])) ib = static_cast<int>(i);
  if (ib < 0) return b;
  double second = -1;
  for (size_t i = 0; i < sim.size(); ++i)
    if (std::isfinite(sim[i]) && std::abs(static_cast<int>(i) - ib) >= 2) second = std::max(second, sim[i]);
  b.d = dlo + ib;
  b.score = sim[ib];
  b.uniqueness = (1.0 - second) / std::max(1.0 - sim[ib], 1e-6);
  return b;
}

}  // namespace

// Windowed mutual information (the fourth candidate cost) against the configured
// descriptor on the same RGB-side candidates of the same pairs: how often each cost's best
// disparity over the whole range is right, and how the uniqueness ratio sorts them.
int run_costs(const std::string& seq, int every, const MatchingOptions& mo, const MutualInformationOptions& mio) {
  GtWalk walk(seq, mo, false);
  const double min_d = walk.min_disparity();
  long n = 0, right_desc = 0, right_mi = 0;
  long accepted = 0, accepted_right = 0, accepted_agree = 0, accepted_agree_right = 0;
  // Per cost: (uniqueness ratio, right) of every candidate, to compare the two rankings at equal counts.
  std::vector<std::pair<double, bool>> ranked[2];
  // The descriptor's ranking over the candidates where the two costs' bests agree (within 1 px).
  std::vector<std::pair<double, bool>> agreeing;
  size_t pairs = 0;
  const double t0 = now_ms();
  for (size_t k = 0; k < walk.size(); k += std::max(1, every), ++pairs) {
    const GtWalk::Pair pair = walk.load(k);
    const RectifiedPair& rp = pair.prepared.rectified;
    const PreparedImage& Rt = pair.prepared.right;
    const WindowMutualInformation mi(rp.left, rp.right, mio);
    const int dlo = static_cast<int>(std::ceil(rp.d_min)), dhi = static_cast<int>(std::floor(rp.d_max));
    for (const auto& t : pair.trace) {
      if (t.fate == CandidateFate::kNoDescriptor || !std::isfinite(t.disparity)) continue;
      const double dgt = walk.gt_disparity(pair, t.left);
      if (!(dgt >= min_d)) continue;  // no GT, or what the precision gate would drop anyway
      const int x = static_cast<int>(t.left.x()), y = static_cast<int>(t.left.y());
      std::vector<double> sim(dhi - dlo + 1, NAN);
      for (int d = dlo; d <= dhi; ++d) {
        const int xr = x - d;
        if (xr < 0 || xr >= Rt.inner.cols || !Rt.inner.at<uint8_t>(y, xr)) continue;  // prepare_image always fills inner
        sim[d - dlo] = mi.similarity(x, xr, y);
      }
      const CurveBest b = best_of_curve(sim, dlo);
      auto is_right = [dgt](double d) { return std::isfinite(d) && std::abs(d - dgt) <= std::max(1.0, 0.05 * dgt); };
      const bool rd = is_right(t.disparity), rm = b.d >= 0 && is_right(b.d);
      ++n;
      right_desc += rd;
      right_mi += rm;
      // The descriptor's ratio is traced for candidates past its similarity floor only; the others
      // rank last.
      ranked[0].emplace_back(std::isfinite(t.uniqueness) ? t.uniqueness : 0.0, rd);
      ranked[1].emplace_back(std::isfinite(b.uniqueness) ? b.uniqueness : 0.0, rm);
      const bool agree = b.d >= 0 && std::abs(b.d - t.disparity) <= 1.0;
      if (agree) agreeing.emplace_back(ranked[0].back());
      if (t.fate == CandidateFate::kAccepted) {
        ++accepted;
        accepted_right += rd;
        accepted_agree += agree;
        accepted_agree_right += agree && rd;
      }
    }
    std::fprintf(stderr, "\rcosts: pair %zu/%zu, %.0f s", k + 1, walk.size(), (now_ms() - t0) / 1000.0);
  }
  std::fprintf(stderr, "\n");
  std::printf("costs %s every %d (%zu pairs): RGB-side candidates with GT d >= %.1f px: %ld\n", seq.c_str(), every, pairs,
              min_d, n);
  std::printf("  best over the range right (within max(1 px, 5%%) of GT): %s %.3f, MI (r %d, %d bins) %.3f\n",
              "ngf2", n ? double(right_desc) / n : 0.0, mio.radius, mio.bins, n ? double(right_mi) / n : 0.0);
  std::printf("  the matcher's accepted ones: %ld, right %.3f; of those where MI's best agrees within 1 px: %ld, right %.3f\n",
              accepted, accepted ? double(accepted_right) / accepted : 0.0, accepted_agree,
              accepted_agree ? double(accepted_agree_right) / accepted_agree : 0.0);
  std::printf("  the N most unique (each cost's own uniqueness ratio): right rate %s | MI | %s where MI agrees (%zu)\n",
              "ngf2", "ngf2", agreeing.size());
  auto by_ratio = [](const auto& a, const auto& b) { return a.first > b.first; };
  for (auto& r : ranked) std::stable_sort(r.begin(), r.end(), by_ratio);
  std::stable_sort(agreeing.begin(), agreeing.end(), by_ratio);
  auto rate = [](const std::vector<std::pair<double, bool>>& r, size_t top) -> double {
    if (top > r.size()) return NAN;
    return std::count_if(r.begin(), r.begin() + top, [](const auto& e) { return e.second; }) / double(top);
  };
  for (size_t top : {50, 100, 200, 500, 1000, 2000, 5000, 10000}) {
    if (top > ranked[0].size()) break;
    std::printf("    N %6zu: %.3f | %.3f | %.3f\n", top, rate(ranked[0], top), rate(ranked[1], top), rate(agreeing, top));
  }
  return 0;
}

}  // namespace vti::matching::bench
