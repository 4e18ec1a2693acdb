#include "core/frontend/coarse_tracker.hpp"

#include <cmath>
#include <array>
#include <map>

namespace vti::frontend {

TrackingReference::TrackingReference(const photometric::ImagePyramid& ref, const CameraModel& K0,
                                     const std::vector<DepthPoint>& points, int max_levels) {
  const int L = std::min(max_levels, ref.levels());
  for (int l = 0; l < L; ++l) {
    const double s = 1.0 / (1 << l);
    K_.push_back(K0.scaled(s));
    const auto& img = ref.level(l);
    // Merge points into level-l pixels by averaging inverse depth: the coarse levels get a dense
    // enough, smooth depth map (DSO's makeCoarseDepthL0 does the same with weights).
    std::map<long, std::array<double, 4>> cells;
    for (const auto& p : points) {
      if (!(p.rho > 0)) continue;
      const double u = (p.u + 0.5) * s - 0.5, v = (p.v + 0.5) * s - 0.5;
      const long key = static_cast<long>(std::lround(v)) * 100000L + std::lround(u);
      auto& c = cells[key];
      c[0] += u;
      c[1] += v;
      c[2] += p.rho;
      c[3] += 1;
    }
    std::vector<LevelPoint> lp;
    lp.reserve(cells.size());
    for (const auto& [key, c] : cells) {
      const double u = c[0] / c[3], v = c[1] / c[3];
      if (!img.inside(u, v, 1.0)) continue;
      lp.push_back({u, v, c[2] / c[3], photometric::interpolate_intensity(img, u, v)});
    }
    levels_.push_back(std::move(lp));
  }
}

namespace {

struct Accum {
  Eigen::Matrix<double, 8, 8> H = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> g = Eigen::Matrix<double, 8, 1>::Zero();
  double energy = 0;
  int n = 0, saturated = 0;
};

// Residuals, Huber-weighted normal equations at one level. Parameters: (v, w) left increment of
// T_new_ref, alpha, b.
Accum linearise(const std::vector<TrackingReference::LevelPoint>& pts, const CameraModel& K,
                const photometric::GradientImage& img, const SE3& T, double alpha, double b, double huber,
                bool affine) {
  Accum a;
  const Mat3 R = T.rotation();
  const Vec3 t = T.translation();
  const double ea = std::exp(alpha);
  for (const auto& p : pts) {
    const Vec3 ray((p.u - K.cx) / K.fx, (p.v - K.cy) / K.fy, 1.0);
    const Vec3 q = R * ray + t * p.rho;  // = rho * (T * X): same projection, no division by rho
    if (q.z() <= 1e-6) continue;
    const double iz = 1.0 / q.z();
    const double u = K.fx * q.x() * iz + K.cx, v = K.fy * q.y() * iz + K.cy;
    if (!img.inside(u, v, 1.0)) continue;
    const Eigen::Vector3d I = photometric::interpolate(img, u, v);
    const double r = I[0] - (ea * p.intensity + b);
    const double ar = std::fabs(r);
    const double w = ar < huber ? 1.0 : huber / ar;
    if (ar >= huber) ++a.saturated;
    a.energy += w * r * r * (2.0 - w);  // Huber energy, as DSO: h(r) scaled by 2
    ++a.n;
    // Point in the new camera: P = q / rho, d pi / d P for the left increment Exp(d) * T.
    const double x = q.x() * iz, y = q.y() * iz;  // normalised
    const double gx = I[1] * K.fx, gy = I[2] * K.fy;
    const double idz = p.rho * iz;                // 1 / z of P
    Eigen::Matrix<double, 8, 1> J;
    J[0] = gx * idz;
    J[1] = gy * idz;
    J[2] = -(gx * x + gy * y) * idz;
    J[3] = -gx * x * y - gy * (1 + y * y);
    J[4] = gx * (1 + x * x) + gy * x * y;
    J[5] = -gx * y + gy * x;
    J[6] = affine ? -ea * p.intensity : 0.0;
    J[7] = affine ? -1.0 : 0.0;
    a.H.noalias() += w * J * J.transpose();
    a.g.noalias() += w * r * J;
  }
  return a;
}

}  // namespace

TrackingResult CoarseTracker::track(const TrackingReference& ref, const photometric::ImagePyramid& frame,
                                    const SE3& T_init, double alpha_init, double b_init, double abort_rmse) const {
  TrackingResult res;
  SE3 T = T_init;
  double alpha = alpha_init, b = b_init;
  const int L = std::min({ref.levels(), frame.levels(), o_.max_levels});
  if (L == 0 || ref.num_points() < 10) return res;
  for (int l = L - 1; l >= 0; --l) {
    const auto& pts = ref.points(l);
    const auto& img = frame.level(l);
    const CameraModel& K = ref.K(l);
    double huber = o_.huber;
    Accum cur = linearise(pts, K, img, T, alpha, b, huber, o_.estimate_affine);
    // DSO doubles the cutoff while most residuals saturate: the guess is far off at this level.
    for (int rep = 0; rep < 3 && cur.n > 0 && cur.saturated > o_.saturated_fraction * cur.n; ++rep) {
      huber *= 2;
      cur = linearise(pts, K, img, T, alpha, b, huber, o_.estimate_affine);
    }
    if (cur.n < 6) return res;
    double lambda = o_.lambda_initial;
    for (int it = 0; it < o_.max_iterations; ++it) {
      ++res.iterations;
      Eigen::Matrix<double, 8, 8> H = cur.H;
      for (int i = 0; i < 8; ++i) H(i, i) *= (1 + lambda);
      if (!o_.estimate_affine) {
        H.block<2, 8>(6, 0).setZero();
        H.block<8, 2>(0, 6).setZero();
        H(6, 6) = H(7, 7) = 1;
      }
      const Eigen::Matrix<double, 8, 1> inc = H.ldlt().solve(-cur.g);
      if (!inc.allFinite()) break;
      const SE3 Tn = SE3::exp(inc.head<6>()) * T;
      const double an = alpha + inc[6], bn = b + inc[7];
      const Accum next = linearise(pts, K, img, Tn, an, bn, huber, o_.estimate_affine);
      // Accept when the mean energy drops (the count may change as points leave the image).
      const bool accept = next.n >= 6 && next.energy / next.n < cur.energy / cur.n;
      if (accept) {
        T = Tn;
        alpha = an;
        b = bn;
        cur = next;
        lambda *= 0.5;
      } else {
        lambda *= 4;
      }
      if (accept && inc.norm() < o_.min_update) break;
    }
    const double rmse = std::sqrt(cur.energy / std::max(1, cur.n));
    if (l == L - 1) {
      res.coarsest_rmse = rmse;
      if (abort_rmse > 0 && rmse > abort_rmse) {
        res.T_new_ref = T;
        return res;
      }
    }
    if (l == 0) {
      res.rmse = rmse;
      res.inlier_fraction = static_cast<double>(cur.n) / std::max<size_t>(1, pts.size());
    }
  }
  res.T_new_ref = T;
  res.alpha = alpha;
  res.b = b;
  res.success = std::isfinite(res.rmse) && res.rmse < o_.max_rmse && res.inlier_fraction >= o_.min_inlier_fraction &&
                std::isfinite(T.translation().norm());
  // Flow statistics at level 0 for the keyframe decision.
  const auto& pts = ref.points(0);
  const CameraModel& K = ref.K(0);
  const Mat3 R = T.rotation();
  const Vec3 t = T.translation();
  double ft = 0, ff = 0, fr = 0;
  int n = 0;
  for (const auto& p : pts) {
    const Vec3 ray((p.u - K.cx) / K.fx, (p.v - K.cy) / K.fy, 1.0);
    const Vec3 qf = R * ray + t * p.rho, qt = ray + t * p.rho, qr = R * ray;
    if (qf.z() <= 1e-6 || qt.z() <= 1e-6 || qr.z() <= 1e-6) continue;
    auto px = [&](const Vec3& q) { return Vec2(K.fx * q.x() / q.z() + K.cx, K.fy * q.y() / q.z() + K.cy); };
    const Vec2 p0(p.u, p.v);
    ff += (px(qf) - p0).squaredNorm();
    ft += (px(qt) - p0).squaredNorm();
    fr += (px(qr) - p0).squaredNorm();
    ++n;
  }
  if (n > 0) {
    res.flow_full = ff / n;
    res.flow_t = ft / n;
    res.flow_rt = fr / n;
  }
  return res;
}

}  // namespace vti::frontend
