#include "core/photometric/pixel_selector.hpp"

#include <algorithm>
#include <cmath>

namespace vti::photometric {

std::vector<float> block_thresholds(const GradientImage& g, int bs, double offset, int* nbx_out, int* nby_out) {
  const int nbx = std::max(1, g.w / bs), nby = std::max(1, g.h / bs);
  std::vector<float> th(static_cast<size_t>(nbx) * nby);
  std::vector<int> hist(51);
  for (int by = 0; by < nby; ++by)
    for (int bx = 0; bx < nbx; ++bx) {
      // Histogram of gradient magnitudes clamped to 50, as DSO does: the median is robust to edges.
      std::fill(hist.begin(), hist.end(), 0);
      int n = 0;
      const int x1 = bx == nbx - 1 ? g.w : (bx + 1) * bs, y1 = by == nby - 1 ? g.h : (by + 1) * bs;
      for (int y = by * bs; y < y1; ++y)
        for (int x = bx * bs; x < x1; ++x) {
          const int m = std::min(50, static_cast<int>(std::sqrt(g.grad_sq(x, y))));
          ++hist[m];
          ++n;
        }
      int acc = 0, med = 50;
      for (int i = 0; i <= 50; ++i) {
        acc += hist[i];
        if (2 * acc >= n) {
          med = i;
          break;
        }
      }
      th[static_cast<size_t>(by) * nbx + bx] = static_cast<float>(med + offset);
    }
  std::vector<float> sm(th.size());
  for (int by = 0; by < nby; ++by)
    for (int bx = 0; bx < nbx; ++bx) {
      double s = 0;
      int c = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = bx + dx, y = by + dy;
          if (x < 0 || y < 0 || x >= nbx || y >= nby) continue;
          s += th[static_cast<size_t>(y) * nbx + x];
          ++c;
        }
      sm[static_cast<size_t>(by) * nbx + bx] = static_cast<float>(s / c);
    }
  if (nbx_out) *nbx_out = nbx;
  if (nby_out) *nby_out = nby;
  return sm;
}

namespace {

/// The smoothed block thresholds with each level-0 column's and row's block, looked up: two
/// integer divisions per visited pixel would dominate a selection pass.
struct BlockThresholds {
  std::vector<float> th;
  int nbx = 0, nby = 0;
  std::vector<int> block_of_x, block_of_y;
};

/// Per pyramid level, each pixel's squared gradient where it passes its block's threshold (times
/// the level's factor) and lies inside the border, else 0: computed once per frame, so that the
/// cell-size adaptation passes only look for maxima instead of re-testing every pixel each time.
struct Candidates {
  struct Level {
    int w = 0, h = 0;
    std::vector<float> score;
  };
  std::vector<Level> levels;
};

Candidates candidates(const ImagePyramid& pyr, const BlockThresholds& bt, double fallback, int border) {
  const GradientImage& g0 = pyr.level(0);
  const int L = std::min(3, pyr.levels());
  Candidates c;
  c.levels.resize(L);
  for (int lvl = 0; lvl < L; ++lvl) {
    const GradientImage& g = pyr.level(lvl);
    const int s = 1 << lvl;
    const double factor = lvl == 0 ? 1.0 : lvl == 1 ? fallback : fallback * fallback;
    auto& out = c.levels[lvl];
    out.w = g.w;
    out.h = g.h;
    out.score.assign(static_cast<size_t>(g.w) * g.h, 0.0f);
    // Inside the border: representative level-0 pixels X = x s + s/2 in [border, w0 - border).
    const int x_lo = std::max(0, (border - s / 2 + s - 1) / s), x_hi = std::min(g.w, (g0.w - border - s / 2 + s - 1) / s);
    for (int y = 0; y < g.h; ++y) {
      const int Y = y * s + s / 2;
      if (Y < border || Y >= g0.h - border) continue;
      float* row = out.score.data() + static_cast<size_t>(y) * g.w;
      // One squared threshold per run of pixels in the same block.
      for (int x = x_lo; x < x_hi;) {
        const int block = bt.block_of_x[x * s + s / 2];
        const double t = bt.th[static_cast<size_t>(bt.block_of_y[Y]) * bt.nbx + block] * factor;
        const double t2 = t * t;
        for (; x < x_hi && bt.block_of_x[x * s + s / 2] == block; ++x) {
          const float gs = g.grad_sq(x, y);
          if (gs > t2) row[x] = gs;
        }
      }
    }
  }
  return c;
}

std::vector<SelectedPixel> select_once(const ImagePyramid& pyr, const Candidates& cand, int d) {
  const GradientImage& g0 = pyr.level(0);
  const int L = static_cast<int>(cand.levels.size());
  std::vector<SelectedPixel> out;
  // Best pixel of a level-0 region above the threshold at pyramid level `lvl` (first of equals).
  auto best_in = [&](int x0, int y0, int size, int lvl, SelectedPixel* sel) {
    const auto& c = cand.levels[lvl];
    const int s = 1 << lvl;
    float best = 0;
    int bx = -1, by = -1;
    const int xe = std::min((x0 + size) / s, c.w), ye = std::min((y0 + size) / s, c.h);
    for (int y = y0 / s; y < ye; ++y) {
      const float* row = c.score.data() + static_cast<size_t>(y) * c.w;
      for (int x = x0 / s; x < xe; ++x)
        if (row[x] > best) {
          best = row[x];
          bx = x;
          by = y;
        }
    }
    if (bx < 0) return false;
    sel->x = bx * s + s / 2;
    sel->y = by * s + s / 2;
    sel->level = lvl;
    sel->grad = std::sqrt(g0.grad_sq(sel->x, sel->y));
    return true;
  };
  for (int y2 = 0; y2 < g0.h; y2 += 4 * d)
    for (int x2 = 0; x2 < g0.w; x2 += 4 * d) {
      bool any2 = false;
      for (int y1 = y2; y1 < y2 + 4 * d; y1 += 2 * d)
        for (int x1 = x2; x1 < x2 + 4 * d; x1 += 2 * d) {
          bool any1 = false;
          for (int y0 = y1; y0 < y1 + 2 * d; y0 += d)
            for (int x0 = x1; x0 < x1 + 2 * d; x0 += d) {
              SelectedPixel s;
              if (best_in(x0, y0, d, 0, &s)) {
                out.push_back(s);
                any1 = true;
              }
            }
          if (!any1 && L > 1) {
            SelectedPixel s;
            if (best_in(x1, y1, 2 * d, 1, &s)) {
              out.push_back(s);
              any1 = true;
            }
          }
          any2 = any2 || any1;
        }
      if (!any2 && L > 2) {
        SelectedPixel s;
        if (best_in(x2, y2, 4 * d, 2, &s)) out.push_back(s);
      }
    }
  return out;
}

}  // namespace

std::vector<SelectedPixel> select_pixels(const ImagePyramid& pyr, const PixelSelectorOptions& o, int border) {
  const GradientImage& g0 = pyr.level(0);
  BlockThresholds bt;
  bt.th = block_thresholds(g0, o.block_size, o.threshold_offset, &bt.nbx, &bt.nby);
  bt.block_of_x.resize(g0.w);
  bt.block_of_y.resize(g0.h);
  for (int x = 0; x < g0.w; ++x) bt.block_of_x[x] = std::min(bt.nbx - 1, x / o.block_size);
  for (int y = 0; y < g0.h; ++y) bt.block_of_y[y] = std::min(bt.nby - 1, y / o.block_size);
  // Start from the cell size a uniform spread would need, then adapt as DSO does: the count
  // scales roughly with 1/d^2.
  double d = std::sqrt(static_cast<double>(g0.w) * g0.h / std::max(1, o.target_points)) * 0.6;
  const Candidates cand = candidates(pyr, bt, o.fallback_factor, border);
  std::vector<SelectedPixel> best;
  for (int it = 0; it < o.iterations; ++it) {
    const int di = std::max(1, static_cast<int>(std::lround(d)));
    auto sel = select_once(pyr, cand, di);
    best = std::move(sel);
    const double ratio = static_cast<double>(best.size()) / o.target_points;
    if (ratio > 0.8 && ratio < 1.25) break;
    if (best.empty()) {
      d *= 0.5;
      if (d < 1) break;
      continue;
    }
    d *= std::sqrt(ratio);
    if (d < 1) d = 1;
  }
  // Too many: keep an evenly spread subset (deterministic stride), strongest first would cluster.
  if (static_cast<int>(best.size()) > o.target_points) {
    std::vector<SelectedPixel> kept;
    const double step = static_cast<double>(best.size()) / o.target_points;
    for (int i = 0; i < o.target_points; ++i) kept.push_back(best[static_cast<size_t>(i * step)]);
    best = std::move(kept);
  }
  return best;
}

}  // namespace vti::photometric
