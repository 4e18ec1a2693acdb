#include "sequences/route.hpp"

#include <algorithm>
#include <cmath>

namespace vti::sequences {

Route Route::build(const SequenceSpec& spec, double lead_out_m, double ds) {
  Route r;
  r.ds_ = ds;
  RoutePoint p;
  r.points_.push_back(p);
  double s = 0;
  for (size_t i = 0; i <= spec.segments.size(); ++i) {
    const bool lead = i == spec.segments.size();
    const double len = lead ? lead_out_m : spec.segments[i].length_m;
    const double turn = lead ? 0.0 : spec.segments[i].turn_deg * M_PI / 180.0;
    // The heading changes along an arc over the closing 60% of the stretch.
    const double arc = 0.6 * len;
    const double kappa = std::abs(turn) > 1e-9 ? turn / arc : 0.0;
    r.seg_start_.push_back(s);
    const int n = std::max(1, static_cast<int>(std::round(len / ds)));
    const double step = len / n;
    for (int k = 0; k < n; ++k) {
      const double local = (k + 0.5) * step;  // midpoint rule for the heading
      const double curv = local > len - arc ? kappa : 0.0;
      const double h_mid = p.heading + 0.5 * curv * step;
      p.xy += step * Vec2(std::cos(h_mid), std::sin(h_mid));
      p.heading += curv * step;
      s += step;
      p.s = s;
      p.segment = lead ? static_cast<int>(spec.segments.size()) - 1 : static_cast<int>(i);
      r.points_.push_back(p);
    }
    if (!lead) r.length_ = s;
  }
  // seg_start_ holds the start of every segment plus the lead-out; make the last entry the end.
  r.seg_start_.back() = r.length_;
  return r;
}

RoutePoint Route::at(double s) const {
  s = std::clamp(s, 0.0, total_length());
  auto it = std::lower_bound(points_.begin(), points_.end(), s,
                             [](const RoutePoint& a, double v) { return a.s < v; });
  if (it == points_.begin()) return *it;
  if (it == points_.end()) return points_.back();
  const RoutePoint& b = *it;
  const RoutePoint& a = *(it - 1);
  const double f = (s - a.s) / std::max(1e-12, b.s - a.s);
  RoutePoint out;
  out.s = s;
  out.xy = a.xy + f * (b.xy - a.xy);
  out.heading = a.heading + f * (b.heading - a.heading);
  out.segment = f < 0.5 ? a.segment : b.segment;
  return out;
}

double Route::distance_to(const Vec2& p) const {
  double best = 1e18;
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(0.5 / ds_));
  for (size_t i = 0; i + stride < points_.size(); i += stride) {
    const Vec2 a = points_[i].xy, b = points_[i + stride].xy;
    const Vec2 ab = b - a;
    const double f = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
    best = std::min(best, (a + f * ab - p).norm());
  }
  return best;
}

}  // namespace vti::sequences
