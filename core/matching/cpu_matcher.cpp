#include "core/matching/cpu_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::matching {

namespace {

// Normalised descriptors of one image row, computed on first use: candidates on the same row
// share their search range, so each descriptor is extracted once per row.
class RowCache {
 public:
  explicit RowCache(const DenseDescriptor& d) : d_(d), n_(d.size()), buf_(static_cast<size_t>(d.width()) * n_), state_(d.width(), 0) {}
  /// nullptr when the pixel has no descriptor or is featureless.
  const float* get(int x, int y) {
    if (y != row_) {
      std::fill(state_.begin(), state_.end(), 0);
      row_ = y;
    }
    if (!d_.valid(x, y)) return nullptr;
    char& s = state_[x];
    float* p = buf_.data() + static_cast<size_t>(x) * n_;
    if (s == 0) s = d_.extract(x, y, p) > 0 ? 1 : 2;
    return s == 1 ? p : nullptr;
  }

 private:
  const DenseDescriptor& d_;
  int n_;
  std::vector<float> buf_;
  std::vector<char> state_;
  int row_ = -1;
};

inline float dot(const float* a, const float* b, int n) {
  float s = 0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

struct SearchResult {
  int best = 0;          // index into the cost array
  double cost = 1, second = 1;
};

// Best and second-best (at least 2 steps away, so the best's own flank does not count).
SearchResult best_of(const std::vector<float>& cost) {
  SearchResult r;
  r.best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  r.cost = cost[r.best];
  r.second = 2.0;
  for (int i = 0; i < static_cast<int>(cost.size()); ++i)
    if (std::abs(i - r.best) >= 2) r.second = std::min<double>(r.second, cost[i]);
  return r;
}

}  // namespace

std::vector<RectifiedMatch> match_rectified(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                            const CpuMatcherOptions& opt, int* candidates_out) {
  require(left.type() == CV_8UC1 && right.type() == CV_8UC1, "match_rectified expects two CV_8UC1 images");
  require(left.size() == right.size(), "match_rectified expects rectified images of one size");
  require(d_max >= d_min, "empty disparity range", {"", 0, "depth range"});
  const DescriptorKind kind = parse_descriptor_kind(opt.descriptor);
  const DenseDescriptor L(left, kind), R(right, kind);
  const int n = L.size(), W = left.cols, H = left.rows;

  // Candidates: strongest RGB gradient per grid cell (coverage over the whole image).
  cv::Mat f, gx, gy, mag;
  left.convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(0, 0), 1.0);
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  // Only the gradient across the epipolar line (x) constrains a row search; an edge parallel to
  // the row slides along it (aperture problem), so candidates are ranked by |g_x| with a
  // penalty when the edge runs near-horizontally.
  mag.create(f.size(), CV_32F);
  for (int y = 0; y < H; ++y) {
    const float* px = gx.ptr<float>(y);
    const float* py = gy.ptr<float>(y);
    float* m = mag.ptr<float>(y);
    for (int x = 0; x < W; ++x) m[x] = std::abs(px[x]) * std::min(1.f, 2.f * std::abs(px[x]) / (std::abs(py[x]) + 1e-3f));
  }
  std::vector<cv::Point> cand;
  const int c = opt.grid_cell_px, r = L.radius();
  for (int y0 = r; y0 < H - r; y0 += c)
    for (int x0 = r; x0 < W - r; x0 += c) {
      float best = static_cast<float>(opt.min_gradient);
      cv::Point p(-1, -1);
      for (int y = y0; y < std::min(y0 + c, H - r); ++y) {
        const float* m = mag.ptr<float>(y);
        for (int x = x0; x < std::min(x0 + c, W - r); ++x)
          if (m[x] >= best) { best = m[x]; p = {x, y}; }
      }
      if (p.x >= 0) cand.push_back(p);
    }
  std::sort(cand.begin(), cand.end(), [](const cv::Point& a, const cv::Point& b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
  if (candidates_out) *candidates_out = static_cast<int>(cand.size());

  RowCache left_rows(L), right_rows(R);
  std::vector<float> cost;
  std::vector<RectifiedMatch> out;
  const int dlo_all = static_cast<int>(std::ceil(d_min)), dhi_all = static_cast<int>(std::floor(d_max));
  for (const auto& p : cand) {
    const float* dl = left_rows.get(p.x, p.y);
    if (!dl) continue;
    // Right pixel x - d must have a full descriptor.
    const int dlo = std::max(dlo_all, p.x - (W - 1 - r)), dhi = std::min(dhi_all, p.x - r);
    if (dhi - dlo < 2) continue;
    cost.assign(dhi - dlo + 1, 1.f);
    for (int d = dlo; d <= dhi; ++d) {
      const float* dr = right_rows.get(p.x - d, p.y);
      if (dr) cost[d - dlo] = 1.f - dot(dl, dr, n);
    }
    const SearchResult s = best_of(cost);
    const double score = 1.0 - s.cost;
    if (score < opt.min_score) continue;
    if (s.best == 0 || s.best == static_cast<int>(cost.size()) - 1) continue;  // at the range edge
    const double uniq = s.second / std::max(s.cost, 1e-6);
    if (uniq < opt.uniqueness_ratio) continue;
    const int d1 = dlo + s.best;

    // Left-right consistency: search the left row for the right pixel's best match.
    const int xr = p.x - d1;
    const float* dr = right_rows.get(xr, p.y);
    const int elo = std::max(dlo_all, r - xr), ehi = std::min(dhi_all, W - 1 - r - xr);
    if (!dr || ehi < elo) continue;
    int d2 = d1;
    float c2 = 2.f;
    for (int d = elo; d <= ehi; ++d) {
      const float* q = left_rows.get(xr + d, p.y);
      const float cc = q ? 1.f - dot(q, dr, n) : 1.f;
      if (cc < c2) { c2 = cc; d2 = d; }
    }
    if (std::abs(d2 - d1) > opt.lr_tolerance_px) continue;

    // Parabolic sub-pixel refinement on the cost curve.
    const double cm = cost[s.best - 1], c0 = cost[s.best], cp = cost[s.best + 1];
    const double den = cm - 2 * c0 + cp;
    double delta = den > 1e-9 ? 0.5 * (cm - cp) / den : 0.0;
    delta = std::clamp(delta, -0.5, 0.5);

    RectifiedMatch m;
    m.disparity = d1 + delta;
    m.left = Vec2(p.x, p.y);
    m.right = Vec2(p.x - m.disparity, p.y);
    m.score = score;
    m.uniqueness = uniq;
    out.push_back(m);
  }
  return out;
}

MatchSet CpuMatcher::match(const MatchRequest& req, const PairGeometry& g) {
  const StereoRectifier& rect = g.rectifier;
  require(!req.rgb_grey.empty() && !req.tir_8u.empty(), "match request " + std::to_string(req.keyframe_id) + " has an empty image");
  const cv::Mat left = rect.rectify_left(req.rgb_grey);
  const cv::Mat right = rect.rectify_right(req.tir_8u);
  const double zmin = options_.min_depth_m > 0 ? options_.min_depth_m : g.min_depth_m;
  const double zmax = options_.max_depth_m > 0 ? options_.max_depth_m : g.max_depth_m;
  require(zmin > 0 && zmax > zmin, "invalid matcher depth range", {"", 0, "min_depth_m/max_depth_m"});
  // d = f B / z; one pixel of slack on each side so the sub-pixel fit has both neighbours.
  const double d_min = std::max(0.0, rect.fb() / zmax - 1.0), d_max = rect.fb() / zmin + 1.0;

  MatchSet set;
  set.keyframe_id = req.keyframe_id;
  set.t_ns = req.t_ns;
  const auto rm = match_rectified(left, right, d_min, d_max, options_, &set.candidates);
  set.matches.reserve(rm.size());
  for (const auto& m : rm) {
    Correspondence c;
    if (!rect.rect_to_left(m.left, &c.uv_rgb) || !rect.rect_to_right(m.right, &c.uv_tir)) continue;
    // Both must land inside their raw images; rectification borders are black.
    if (!rect.left().model.in_image(c.uv_rgb) || !rect.right().model.in_image(c.uv_tir)) continue;
    c.score = m.score;
    c.uniqueness = m.uniqueness;
    set.matches.push_back(c);
  }
  return set;
}

}  // namespace vti::matching
