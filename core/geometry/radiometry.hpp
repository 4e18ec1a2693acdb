#pragma once
// A thermal camera's radiometric calibration in FLIR's Planck form:
//
//   counts(T) = R1 / (R2 * (exp(B / T) - F)) + O,     T = B / ln(R1 / (R2 * (counts - O)) + F)
//
// T is the apparent (blackbody-equivalent) temperature in kelvin: the scene's emissivity and
// reflections are not corrected for, as FLIR's own "object parameters" would be.
#include <cmath>
#include <limits>

namespace vti {

struct PlanckRadiometry {
  double R1 = 0, R2 = 1, B = 0, F = 1, O = 0;

  double counts(double t_k) const { return R1 / (R2 * (std::exp(B / t_k) - F)) + O; }
  /// NaN where the counts lie outside the model's range (at or below O, or beyond the F asymptote).
  double temperature_k(double counts) const {
    const double s = counts - O;
    if (!(s > 0)) return std::numeric_limits<double>::quiet_NaN();
    const double arg = R1 / (R2 * s) + F;
    if (!(arg > 1)) return std::numeric_limits<double>::quiet_NaN();
    return B / std::log(arg);
  }
  /// All constants finite, R1, R2 and B positive.
  bool valid() const {
    return std::isfinite(R1) && std::isfinite(R2) && std::isfinite(B) && std::isfinite(F) && std::isfinite(O) &&
           R1 > 0 && R2 > 0 && B > 0;
  }
};

}  // namespace vti
