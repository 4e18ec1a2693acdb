#pragma once
// A metric inverse-depth prior on one point (from a cross-spectral or stereo match):
//   r = (rho - rho_hat) / sigma_rho,   one parameter block of size 1 (the point's inverse depth).
#include <ceres/sized_cost_function.h>

namespace vti::backend {

class InverseDepthPriorFactor : public ceres::SizedCostFunction<1, 1> {
 public:
  /// sigma_rho > 0 (throws vti::Error otherwise).
  InverseDepthPriorFactor(double rho_hat, double sigma_rho);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  double rho_hat() const { return rho_hat_; }
  double sigma_rho() const { return sigma_rho_; }

 private:
  double rho_hat_;
  double sigma_rho_;
};

}  // namespace vti::backend
