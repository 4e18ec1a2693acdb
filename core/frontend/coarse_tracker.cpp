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

// Normal equations over N parameters: the (v, w) left increment of T_new_ref (host camera), then
// (alpha, b) of each stream.
template <int N>
struct Accum {
  Eigen::Matrix<double, N, N> H = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> g = Eigen::Matrix<double, N, 1>::Zero();
  double energy = 0;
  int n = 0, saturated = 0;
};

// One stream's Huber-weighted residuals at one level, added to `a`. T is the stream camera's
// new-from-reference transform; `adj` (null for the host stream) maps the host increment into the
// stream camera's (Ad(T_cs_c0)); the stream's affine parameters sit at `aff`.
template <int N>
void linearise(const std::vector<TrackingReference::LevelPoint>& pts, const CameraModel& K,
               const photometric::GradientImage& img, const SE3& T, double alpha, double b, double huber, bool affine,
               const Mat6* adj, int aff, Accum<N>* a) {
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
    if (ar >= huber) ++a->saturated;
    a->energy += w * r * r * (2.0 - w);  // Huber energy, as DSO: h(r) scaled by 2
    ++a->n;
    // Point in the new camera: P = q / rho, d pi / d P for the left increment Exp(d) * T.
    const double x = q.x() * iz, y = q.y() * iz;  // normalised
    const double gx = I[1] * K.fx, gy = I[2] * K.fy;
    const double idz = p.rho * iz;                // 1 / z of P
    Eigen::Matrix<double, N, 1> J = Eigen::Matrix<double, N, 1>::Zero();
    Eigen::Matrix<double, 6, 1> Jp;
    Jp[0] = gx * idz;
    Jp[1] = gy * idz;
    Jp[2] = -(gx * x + gy * y) * idz;
    Jp[3] = -gx * x * y - gy * (1 + y * y);
    Jp[4] = gx * (1 + x * x) + gy * x * y;
    Jp[5] = -gx * y + gy * x;
    J.template head<6>() = adj ? Eigen::Matrix<double, 6, 1>(adj->transpose() * Jp) : Jp;
    J[aff] = affine ? -ea * p.intensity : 0.0;
    J[aff + 1] = affine ? -1.0 : 0.0;
    a->H.noalias() += w * J * J.transpose();
    a->g.noalias() += w * r * J;
  }
}

/// The streams being aligned: the host, and optionally the partner with its extrinsic.
struct Streams {
  const TrackingReference* ref[2] = {nullptr, nullptr};
  const photometric::ImagePyramid* frame[2] = {nullptr, nullptr};
  SE3 T_cs_c0;  ///< partner camera from host camera
  Mat6 adj = Mat6::Identity();
  int count = 1;
};

template <int N>
Accum<N> linearise_all(const Streams& s, int l, const SE3& T, const double* ab, double huber, bool affine) {
  Accum<N> a;
  linearise<N>(s.ref[0]->points(l), s.ref[0]->K(l), s.frame[0]->level(l), T, ab[0], ab[1], huber, affine, nullptr, 6, &a);
  if (s.count > 1)
    linearise<N>(s.ref[1]->points(l), s.ref[1]->K(l), s.frame[1]->level(l), s.T_cs_c0 * T * s.T_cs_c0.inverse(), ab[2],
                 ab[3], huber, affine, &s.adj, 8, &a);
  return a;
}

// Flow statistics at level 0 of the host stream, for the keyframe decision.
void flow_statistics(const TrackingReference& ref, const SE3& T, TrackingResult* res) {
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
    res->flow_full = ff / n;
    res->flow_t = ft / n;
    res->flow_rt = fr / n;
  }
}

template <int N>
TrackingResult track_streams(const CoarseTrackerOptions& o, const Streams& s, const SE3& T_init, const double* ab_init,
                             double abort_rmse) {
  TrackingResult res;
  SE3 T = T_init;
  std::array<double, 4> ab{ab_init[0], ab_init[1], s.count > 1 ? ab_init[2] : 0.0, s.count > 1 ? ab_init[3] : 0.0};
  int L = std::min({s.ref[0]->levels(), s.frame[0]->levels(), o.max_levels});
  size_t total_points = s.ref[0]->num_points();
  if (s.count > 1) {
    L = std::min({L, s.ref[1]->levels(), s.frame[1]->levels()});
    total_points += s.ref[1]->num_points();
  }
  if (L == 0 || s.ref[0]->num_points() < 10) return res;
  for (int l = L - 1; l >= 0; --l) {
    double huber = o.huber;
    Accum<N> cur = linearise_all<N>(s, l, T, ab.data(), huber, o.estimate_affine);
    // DSO doubles the cutoff while most residuals saturate: the guess is far off at this level.
    for (int rep = 0; rep < 3 && cur.n > 0 && cur.saturated > o.saturated_fraction * cur.n; ++rep) {
      huber *= 2;
      cur = linearise_all<N>(s, l, T, ab.data(), huber, o.estimate_affine);
    }
    if (cur.n < 6) return res;
    double lambda = o.lambda_initial;
    for (int it = 0; it < o.max_iterations; ++it) {
      ++res.iterations;
      Eigen::Matrix<double, N, N> H = cur.H;
      for (int i = 0; i < N; ++i) H(i, i) *= (1 + lambda);
      if (!o.estimate_affine) {
        H.template block<N - 6, N>(6, 0).setZero();
        H.template block<N, N - 6>(0, 6).setZero();
        for (int i = 6; i < N; ++i) H(i, i) = 1;
      }
      const Eigen::Matrix<double, N, 1> inc = H.ldlt().solve(-cur.g);
      if (!inc.allFinite()) break;
      const SE3 Tn = SE3::exp(inc.template head<6>()) * T;
      std::array<double, 4> abn = ab;
      for (int i = 6; i < N; ++i) abn[static_cast<size_t>(i - 6)] += inc[i];
      const Accum<N> next = linearise_all<N>(s, l, Tn, abn.data(), huber, o.estimate_affine);
      // Accept when the mean energy drops (the count may change as points leave the image).
      const bool accept = next.n >= 6 && next.energy / next.n < cur.energy / cur.n;
      if (accept) {
        T = Tn;
        ab = abn;
        cur = next;
        lambda *= 0.5;
      } else {
        lambda *= 4;
      }
      if (accept && inc.norm() < o.min_update) break;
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
      res.inlier_fraction = static_cast<double>(cur.n) / std::max<size_t>(1, total_points);
    }
  }
  res.T_new_ref = T;
  res.alpha = ab[0];
  res.b = ab[1];
  res.alpha1 = ab[2];
  res.b1 = ab[3];
  res.streams = s.count;
  res.success = std::isfinite(res.rmse) && res.rmse < o.max_rmse && res.inlier_fraction >= o.min_inlier_fraction &&
                std::isfinite(T.translation().norm());
  flow_statistics(*s.ref[0], T, &res);
  return res;
}

}  // namespace

TrackingResult CoarseTracker::track(const TrackingReference& ref, const photometric::ImagePyramid& frame,
                                    const SE3& T_init, double alpha_init, double b_init, double abort_rmse) const {
  Streams s;
  s.ref[0] = &ref;
  s.frame[0] = &frame;
  const double ab[2] = {alpha_init, b_init};
  return track_streams<8>(o_, s, T_init, ab, abort_rmse);
}

TrackingResult CoarseTracker::track(const TrackingReference& ref, const photometric::ImagePyramid& frame,
                                    const PartnerStream& partner, const SE3& T_init, const std::array<double, 4>& ab_init,
                                    double abort_rmse) const {
  Streams s;
  s.ref[0] = &ref;
  s.frame[0] = &frame;
  s.ref[1] = partner.ref;
  s.frame[1] = partner.frame;
  s.T_cs_c0 = partner.T_cs_c0;
  s.adj = partner.T_cs_c0.adjoint();
  s.count = 2;
  return track_streams<10>(o_, s, T_init, ab_init.data(), abort_rmse);
}

}  // namespace vti::frontend
