#include "core/backend/inverse_depth_prior_factor.hpp"

#include <cmath>
#include <string>

#include "core/common/error.hpp"

namespace vti::backend {

InverseDepthPriorFactor::InverseDepthPriorFactor(double rho_hat, double sigma_rho)
    : rho_hat_(rho_hat), sigma_rho_(sigma_rho) {
  require(std::isfinite(rho_hat), "inverse-depth prior must be finite", {"", 0, "rho_hat"});
  require(sigma_rho > 0 && std::isfinite(sigma_rho),
          "inverse-depth prior sigma must be positive (got " + std::to_string(sigma_rho) + ")", {"", 0, "sigma_rho"});
}

bool InverseDepthPriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  residuals[0] = (parameters[0][0] - rho_hat_) / sigma_rho_;
  if (jacobians && jacobians[0]) jacobians[0][0] = 1.0 / sigma_rho_;
  return true;
}

}  // namespace vti::backend
