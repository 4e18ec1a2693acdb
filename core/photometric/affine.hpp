#pragma once
// Affine brightness model and the per-pixel robust transform shared by the photometric costs.
#include <cmath>

namespace vti::photometric {

/// Per frame and camera (a, b) as in DSO: I_t[p'] ~ a_th * I_h[p] + b_th with
/// a_th = exp(a_t - a_h) * exposure_t / exposure_h and b_th = b_t - a_th * b_h.
struct AffineRelative {
  double a = 1, b = 0;
};
inline AffineRelative relative_affine(const double* ab_host, const double* ab_target, double exposure_ratio = 1.0) {
  AffineRelative r;
  r.a = std::exp(ab_target[0] - ab_host[0]) * exposure_ratio;
  r.b = ab_target[1] - r.a * ab_host[1];
  return r;
}

/// Huber as a residual transform: 0.5 * huber_residual(r)^2 == Huber_k(r), with a continuous
/// derivative. Lets Ceres minimise a per-pixel Huber loss (Ceres' LossFunction acts on a whole
/// 8-pixel block) with exact Jacobians. `*d` receives d(out)/d(r).
inline double huber_residual(double r, double k, double* d) {
  const double ar = std::fabs(r);
  if (ar <= k) {
    *d = 1.0;
    return r;
  }
  const double m = std::sqrt(2.0 * k * ar - k * k);
  *d = k / m;
  return r > 0 ? m : -m;
}

}  // namespace vti::photometric
