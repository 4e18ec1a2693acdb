// The RGB side and the TIR side of the search together, and the growing pass on top.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "core/matching/rectified_search.hpp"

namespace vti::matching {

namespace {

// The TIR-side search on prepared images: mirroring both rectified images turns
// x_tir = x_rgb - d into x'_rgb = x'_tir - d, so the same search with the roles swapped picks its
// candidates on TIR edges: those are mostly shape and material boundaries, which the RGB image
// shares more often than its own texture.
// `left_mirrored` / `right_mirrored`: the mirrored() views of the RGB and TIR images.
std::vector<RectifiedMatch> match_prepared_tir_side(const PreparedImage& left_mirrored, const PreparedImage& right_mirrored, double d_min,
                                                    double d_max, const CpuMatcherOptions& opt, int* candidates,
                                                    std::vector<CandidateTrace>* trace, TraceDetail detail,
                                                    const CandidateWindow* window = nullptr) {
  const double W1 = left_mirrored.image.cols - 1;
  // A window given in TIR pixels, looked up at the mirrored candidate's TIR pixel.
  CandidateWindow mirrored_window;
  if (window) {
    mirrored_window.radius_px = window->radius_px;
    mirrored_window.candidates = window->candidates;  // already the mirrored TIR image's
    if (window->centre) mirrored_window.centre = [&](int x, int y) { return window->centre(static_cast<int>(W1) - x, y); };
  }
  auto rev = match_prepared(right_mirrored, left_mirrored, d_min, d_max, opt, candidates, trace, detail,
                            window ? &mirrored_window : nullptr, SearchSide::kTir);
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
                  std::vector<RectifiedMatch>* out) {
  CpuMatcherOptions o = opt;
  o.uniqueness_ratio = opt.grow_uniqueness;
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
    auto grown = match_prepared(left, right, d_min, d_max, o, nullptr, nullptr, TraceDetail::kFates, &rgb_window);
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
                                                      std::vector<CandidateTrace>* tir_trace, TraceDetail detail) {
  // Each side's candidates once (growing searches them again unless it has a grid of its own).
  const std::vector<cv::Point> rgb_candidates = select_candidates(left, opt);
  const CandidateWindow rgb_list{{}, 0.0, &rgb_candidates};
  auto out = match_prepared(left, right, d_min, d_max, opt, candidates, trace, detail, &rgb_list);
  // Growing, on the first pass's candidates or on its own grid; the mirrored views are null
  // without the TIR side.
  auto grow = [&](const PreparedImage* left_mirrored, const PreparedImage* right_mirrored, const std::vector<cv::Point>& tir_first) {
    if (opt.grow_rounds <= 0) return;
    if (opt.grow_grid_cell_px <= 0) {
      grow_matches(left, right, left_mirrored, right_mirrored, d_min, d_max, opt, rgb_candidates, tir_first, &out);
      return;
    }
    CpuMatcherOptions g = opt;
    g.grid_cell_px = g.tir_grid_cell_px = opt.grow_grid_cell_px;
    grow_matches(left, right, left_mirrored, right_mirrored, d_min, d_max, opt, select_candidates(left, g),
                 right_mirrored ? select_candidates(*right_mirrored, g, SearchSide::kTir) : std::vector<cv::Point>{}, &out);
  };
  if (!opt.tir_candidates) {
    grow(nullptr, nullptr, {});
    return out;
  }
  int tir_candidates = 0;
  const PreparedImage left_mirrored = left.mirrored(), right_mirrored = right.mirrored();
  const std::vector<cv::Point> tir_side_candidates = select_candidates(right_mirrored, opt, SearchSide::kTir);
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

}  // namespace vti::matching
