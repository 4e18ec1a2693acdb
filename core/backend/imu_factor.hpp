#pragma once
// IMU preintegration factor between keyframes i and j (Forster 2017, eq. 45), plus the bias
// random walk, in one 15-dimensional residual:
//   r_R  = Log( (dR Exp(J_R_bg dbg))^T R_i^T R_j )
//   r_v  = R_i^T (v_j - v_i - g dt) - (dv + J_v_bg dbg + J_v_ba dba)
//   r_p  = R_i^T (p_j - p_i - v_i dt - 1/2 g dt^2) - (dp + J_p_bg dbg + J_p_ba dba)
//   r_bg = b_g,j - b_g,i,   r_ba = b_a,j - b_a,i
// with dbg = b_g,i - b_g,lin, dba = b_a,i - b_a,lin. Whitened by the inverse square root of
// blockdiag(Sigma_preint (9x9), sigma_bg^2 dt I, sigma_ba^2 dt I).
// Parameters: pose_i (7), speedbias_i (9), pose_j (7), speedbias_j (9); see parameter_blocks.hpp.
#include <ceres/sized_cost_function.h>

#include <memory>

#include "core/imu/preintegration.hpp"

namespace vti::backend {

using Mat15 = Eigen::Matrix<double, 15, 15>;
using Vec15 = Eigen::Matrix<double, 15, 1>;

/// How far a state pair is from the preintegrated motion (diagnostics and health checks).
struct ImuFactorError {
  double rotation_deg = 0;  ///< |r_R|
  double velocity_mps = 0;  ///< |r_v|, in body frame i
  double position_m = 0;    ///< |r_p|, in body frame i
  double chi2 = 0;          ///< whitened squared norm of the 15-d residual
};

class ImuFactor : public ceres::SizedCostFunction<15, 7, 9, 7, 9> {
 public:
  /// The preintegration is shared: the estimator may repropagate it between solves (call
  /// refresh_weight() afterwards so the information matches the new covariance).
  explicit ImuFactor(std::shared_ptr<const imu::Preintegration> preint);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  /// Recomputes the square-root information from the preintegration's current covariance.
  void refresh_weight();

  /// Unweighted residual (tests, diagnostics).
  Vec15 raw_residual(double const* const* parameters) const;
  const Mat15& sqrt_information() const { return sqrt_info_; }
  /// raw_residual summarised: rotation, velocity and position norms and the chi2.
  ImuFactorError error(double const* const* parameters) const;
  const imu::Preintegration& preintegration() const { return *preint_; }

 private:
  std::shared_ptr<const imu::Preintegration> preint_;
  Mat15 sqrt_info_;
};

}  // namespace vti::backend
