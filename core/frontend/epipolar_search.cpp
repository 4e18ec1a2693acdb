#include "core/frontend/epipolar_search.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "core/photometric/affine.hpp"

namespace vti::frontend {

using photometric::kPattern;
using photometric::kPatternSize;

namespace {

// Energy of the pattern with the target pixel of the pattern centre at (u, v): DSO's trace
// shifts the host pattern rigidly, which is accurate for the small baselines it works at. The
// shift also keeps the bilinear weights of all 8 pixels equal (integer offsets), so they are
// computed once. The sum stops once it exceeds `stop_above` (every term is >= 0), returning the
// partial sum, which is then also above it: the caller passes a bound beyond which the value
// cannot matter. 1e30 when a pattern pixel's lookup would leave the image.
double pattern_energy(const photometric::HostPatch& patch, const photometric::GradientImage& tg, double u, double v,
                      double a, double b, double huber, double stop_above = std::numeric_limits<double>::infinity()) {
  constexpr int r = photometric::kPatternRadius;
  if (!tg.inside(u - r, v - r, 1.0) || !tg.inside(u + r, v + r, 1.0)) return 1e30;
  const auto centre = photometric::BilinearLookup::at(tg, u, v);
  double e = 0;
  for (int k = 0; k < kPatternSize; ++k) {
    const double res = centre.intensity(kPattern[k][0], kPattern[k][1]) - (a * patch.intensity[k] + b);
    const double ar = std::fabs(res);
    e += ar < huber ? res * res : huber * (2 * ar - huber);
    if (e > stop_above) return e;
  }
  return e;
}

// Samples closer than this (in steps) to the best one do not count as its rival (second best).
constexpr int kRivalExclusion = 2;

}  // namespace

bool project_pinhole(const CameraModel& K, const Vec3& p, Vec2* uv) {
  if (p.z() <= 1e-6) return false;
  *uv = Vec2(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
  return true;
}

EpipolarResult epipolar_search(const photometric::HostPatch& patch, const CameraModel& Kh, const CameraModel& Kt,
                               const photometric::GradientImage& tg, const SE3& T_t_h, double rho_lo, double rho_hi,
                               double a, double b, const EpipolarSearchOptions& o) {
  EpipolarResult res;
  const Vec3 ray((patch.uv.x() - Kh.cx) / Kh.fx, (patch.uv.y() - Kh.cy) / Kh.fy, 1.0);
  const Mat3 R = T_t_h.rotation();
  const Vec3 t = T_t_h.translation();
  // Projection at inverse depth rho: pi(R ray + rho t) (rho-scaled point, same pixel).
  auto px_at = [&](double rho, Vec2* uv) { return project_pinhole(Kt, R * ray + rho * t, uv); };
  Vec2 u0, u1;
  rho_lo = std::max(rho_lo, 1e-6);
  if (!px_at(rho_lo, &u0) || !px_at(rho_hi, &u1)) {
    // Clip the far end to something in front of the camera.
    res.fail = EpipolarResult::Fail::kOutOfBounds;
    return res;
  }
  const double len = (u1 - u0).norm();
  res.pixel_length = len;
  const int steps = std::clamp(static_cast<int>(std::ceil(len / o.step_px)), 1, o.max_steps);
  std::vector<double> energies(steps + 1);
  int best = -1;
  double best_e = 1e30;
  // The segment's samples are uniform in pixels: the points R ray + rho t for rho in
  // [rho_lo, rho_hi] lie on one 3-D line, whose image is the line from u0 to u1, so sample i is
  // at u0 + (i / steps) (u1 - u0). Its inverse depth is recovered only where it is needed.
  const Vec3 r0 = R * ray, q0 = r0 + rho_lo * t, q1 = r0 + rho_hi * t;
  const Vec3 n0 = q0 / q0.z(), n1 = q1 / q1.z();
  auto rho_at = [&](int i) {
    const double f = static_cast<double>(i) / steps;
    const Vec3 q = (1 - f) * n0 + f * n1;
    // q ~ R ray + rho t: least squares on the 2 image coordinates.
    const Vec2 A(t.x() - q.x() * t.z(), t.y() - q.y() * t.z());
    const Vec2 B(q.x() * r0.z() - r0.x(), q.y() * r0.z() - r0.y());
    return A.squaredNorm() > 1e-18 ? A.dot(B) / A.squaredNorm() : rho_lo;
  };
  const Vec2 du = (u1 - u0) / steps;
  // Exact pruning: of any two samples more than 2 * kRivalExclusion steps apart, one lies outside
  // the final best's exclusion zone, so the second best is at most the larger of the two. A
  // sample above the smallest such pair maximum (`irrelevant_above`) can be neither the best nor
  // the second best, and its energy sum may stop early. Same results, a fraction of the reads.
  double irrelevant_above = std::numeric_limits<double>::infinity();
  double min_far_before = std::numeric_limits<double>::infinity();  // min energy up to i - 2k - 1
  for (int i = 0; i <= steps; ++i) {
    const Vec2 uv = i == steps ? u1 : Vec2(u0 + static_cast<double>(i) * du);
    energies[i] = pattern_energy(patch, tg, uv.x(), uv.y(), a, b, o.huber, irrelevant_above);
    if (energies[i] < best_e) {
      best_e = energies[i];
      best = i;
    }
    if (i - 2 * kRivalExclusion - 1 >= 0)
      min_far_before = std::min(min_far_before, energies[i - 2 * kRivalExclusion - 1]);
    if (o.prune_scan) irrelevant_above = std::min(irrelevant_above, std::max(energies[i], min_far_before));
  }
  if (best < 0 || best_e >= 1e29) {
    res.fail = EpipolarResult::Fail::kOutOfBounds;
    return res;
  }
  const double rho_first = rho_at(0), rho_last = rho_at(steps);
  // Second best outside the +-2 step neighbourhood of the minimum.
  double second = 1e30;
  for (int i = 0; i <= steps; ++i)
    if (std::abs(i - best) > kRivalExclusion && energies[i] < second) second = energies[i];
  res.quality = second / std::max(best_e, 1e-6);
  // Gauss-Newton on rho around the best sample.
  const double rho_best = rho_at(best);
  double rho = rho_best;
  for (int it = 0; it < o.gn_iterations; ++it) {
    double H = 0, g = 0;
    const Vec3 p = R * ray + rho * t;
    if (p.z() <= 1e-6) break;
    const double iz = 1.0 / p.z();
    const Vec2 uv(Kt.fx * p.x() * iz + Kt.cx, Kt.fy * p.y() * iz + Kt.cy);
    const Vec2 duv(Kt.fx * (t.x() - p.x() * iz * t.z()) * iz, Kt.fy * (t.y() - p.y() * iz * t.z()) * iz);
    bool ok = true;
    for (int k = 0; k < kPatternSize && ok; ++k) {
      const double x = uv.x() + kPattern[k][0], y = uv.y() + kPattern[k][1];
      if (!tg.inside(x, y, 1.0)) {
        ok = false;
        break;
      }
      const Eigen::Vector3d I = photometric::interpolate(tg, x, y);
      const double r = I[0] - (a * patch.intensity[k] + b);
      const double w = std::fabs(r) < o.huber ? 1.0 : o.huber / std::fabs(r);
      const double J = I[1] * duv.x() + I[2] * duv.y();
      H += w * J * J;
      g += w * J * r;
    }
    if (!ok || H < 1e-12) break;
    const double step = -g / H;
    const double rho_new = std::clamp(rho + step, std::min(rho_first, rho_last), std::max(rho_first, rho_last));
    rho = rho_new;
    if (std::fabs(step) * duv.norm() < 0.01) break;
  }
  Vec2 uv;
  res.energy = px_at(rho, &uv) ? pattern_energy(patch, tg, uv.x(), uv.y(), a, b, o.huber) : 1e30;
  if (res.energy > energies[best]) {
    rho = rho_best;
    res.energy = energies[best];
  }
  res.rho = rho;
  // +-1 px interval along the line (the search resolution); the caller narrows it by re-tracing.
  const double drho_px = steps > 0 ? std::fabs(rho_last - rho_first) / std::max(1.0, len) : 0;
  res.rho_min = std::max(0.0, rho - drho_px);
  res.rho_max = rho + drho_px;
  if (res.energy > o.max_energy_per_px * kPatternSize) {
    res.fail = EpipolarResult::Fail::kHighEnergy;
    return res;
  }
  if (best == 0 || best == steps) {
    // A minimum at the end of the segment is not a minimum; for stereo the far end (rho_lo)
    // is legitimately the best for distant points, keep those as "far" only when unambiguous.
    if (best == steps) {
      res.fail = EpipolarResult::Fail::kNoMinimum;
      return res;
    }
  }
  if (res.quality < o.min_quality) {
    res.fail = EpipolarResult::Fail::kAmbiguous;
    return res;
  }
  res.ok = true;
  return res;
}

}  // namespace vti::frontend
