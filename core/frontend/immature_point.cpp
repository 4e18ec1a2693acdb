#include "core/frontend/immature_point.hpp"

#include <algorithm>
#include <cmath>

namespace vti::frontend {

using photometric::kPattern;
using photometric::kPatternSize;

ImmaturePoint make_immature_point(const photometric::GradientImage& host, const Vec2& uv, double gradient_c,
                                  double rho_min, double rho_max) {
  ImmaturePoint p;
  p.patch = photometric::make_host_patch(host, uv, gradient_c);
  for (int k = 0; k < kPatternSize; ++k) {
    const double x = uv.x() + kPattern[k][0], y = uv.y() + kPattern[k][1];
    if (!host.inside(x, y, 0.0)) continue;
    const Eigen::Vector3d v = photometric::interpolate(host, x, y);
    const Eigen::Vector2d g(v[1], v[2]);
    p.grad_h += g * g.transpose();
  }
  p.rho_min = rho_min;
  p.rho_max = rho_max;
  return p;
}

TraceStatus trace_immature_point(ImmaturePoint* p, const CameraModel& Kh, const CameraModel& Kt,
                                 const photometric::GradientImage& target, const SE3& T_t_h, double a, double b,
                                 const EpipolarSearchOptions& search, const ImmaturePointOptions& o) {
  if (p->dropped) return TraceStatus::kOutOfBounds;
  const Vec3 ray((p->patch.uv.x() - Kh.cx) / Kh.fx, (p->patch.uv.y() - Kh.cy) / Kh.fy, 1.0);
  const Vec3 r0 = T_t_h.rotation() * ray;
  const Vec3 t = T_t_h.translation();
  Vec2 u0, u1;
  if (!project_pinhole(Kt, r0 + p->rho_min * t, &u0) || !project_pinhole(Kt, r0 + p->rho_max * t, &u1) ||
      !target.inside(u0.x(), u0.y(), 3.0) || !target.inside(u1.x(), u1.y(), 3.0)) {
    // DSO drops a point once its far end leaves the image; the near end leaving is as final for
    // a forward-moving camera. (A wide first interval may still reach inside: searched below.)
    if (p->good_traces > 0 || !target.inside(u0.x(), u0.y(), 3.0)) {
      p->last = TraceStatus::kOutOfBounds;
      p->dropped = true;
      return p->last;
    }
  }
  const double len = (u1 - u0).norm();
  const bool traced = p->good_traces > 0;
  if (traced && len < o.slack_interval_px) {
    p->pixel_interval = len;
    return p->last = TraceStatus::kSkipped;
  }
  // Expected error along the line from the host gradient: small when the gradient runs along the
  // line, large when the line follows an edge (DSO's 0.2 + 0.2 (a + b) / a).
  Vec2 dir = len > 1e-9 ? Vec2((u1 - u0) / len) : Vec2(1, 0);
  const double ga = dir.dot(p->grad_h * dir);
  const Vec2 perp(dir.y(), -dir.x());
  const double gb = perp.dot(p->grad_h * perp);
  double err = ga > 1e-9 ? 0.2 + 0.2 * (ga + gb) / ga : 1e9;
  if (traced && err * o.min_improvement_factor > len) {
    p->pixel_interval = len;
    return p->last = TraceStatus::kBadCondition;
  }
  err = std::min(err, 10.0);
  EpipolarSearchOptions so = search;
  so.max_steps = o.max_steps;
  const auto r = epipolar_search(p->patch, Kh, Kt, target, T_t_h, p->rho_min, p->rho_max, a, b, so);
  switch (r.fail) {
    case EpipolarResult::Fail::kOutOfBounds:
      p->dropped = true;
      return p->last = TraceStatus::kOutOfBounds;
    case EpipolarResult::Fail::kHighEnergy:
      if (++p->outlier_traces >= o.max_outlier_traces) p->dropped = true;
      return p->last = TraceStatus::kOutlier;
    case EpipolarResult::Fail::kAmbiguous:
    case EpipolarResult::Fail::kNoMinimum:
      // The interval is kept: narrowing onto one of two equal minima would make a wrong depth
      // look certain. The quality blocks activation until a trace is unambiguous.
      p->quality = r.quality;
      p->pixel_interval = len;
      return p->last = TraceStatus::kAmbiguous;
    case EpipolarResult::Fail::kNone: break;
  }
  // Narrow to the match +- err pixels (inverse depth per pixel from the searched segment).
  const double drho_px = std::fabs(p->rho_max - p->rho_min) / std::max(len, 1e-9);
  const double half = err * drho_px;
  const double lo = std::max(r.rho - half, 1e-4);
  const double hi = r.rho + half;
  p->rho_min = lo;
  p->rho_max = hi;
  p->quality = r.quality;
  p->pixel_interval = 2 * err;
  ++p->good_traces;
  return p->last = TraceStatus::kGood;
}

bool ready_to_activate(const ImmaturePoint& p, const ImmaturePointOptions& o) {
  if (p.dropped || p.good_traces == 0) return false;
  const bool status_ok =
      p.last == TraceStatus::kGood || p.last == TraceStatus::kSkipped || p.last == TraceStatus::kBadCondition;
  return status_ok && p.pixel_interval < o.max_pixel_interval && p.quality > o.min_quality && p.rho_min + p.rho_max > 0;
}

}  // namespace vti::frontend
