#include "core/backend/imu_factor.hpp"

#include <Eigen/Cholesky>

#include "core/backend/parameter_blocks.hpp"
#include "core/common/error.hpp"

namespace vti::backend {

ImuFactor::ImuFactor(std::shared_ptr<const imu::Preintegration> preint) : preint_(std::move(preint)) {
  require(preint_ != nullptr, "ImuFactor needs a preintegration");
  require(preint_->dt() > 0, "ImuFactor needs a preintegration over a positive interval", {"", 0, "imu.dt"});
  refresh_weight();
}

void ImuFactor::refresh_weight() {
  Mat15 cov = Mat15::Zero();
  cov.topLeftCorner<9, 9>() = preint_->covariance();
  const double dt = preint_->dt();
  const auto& n = preint_->noise();
  cov.block<3, 3>(9, 9) = Mat3::Identity() * n.gyro_random_walk * n.gyro_random_walk * dt;
  cov.block<3, 3>(12, 12) = Mat3::Identity() * n.accel_random_walk * n.accel_random_walk * dt;
  // Cov = L L^T  =>  information = L^-T L^-1, so L^-1 whitens the residual.
  Eigen::LLT<Mat15> llt(cov);
  require(llt.info() == Eigen::Success, "IMU preintegration covariance is not positive definite", {"", 0, "imu.noise"});
  const Mat15 L = llt.matrixL();
  sqrt_info_ = L.triangularView<Eigen::Lower>().solve(Mat15::Identity());
}

namespace {
struct ImuState {
  Mat3 R;
  Vec3 p, v, bg, ba;
};
ImuState unpack(const double* pose, const double* sb) {
  const SE3 T = block_to_se3(pose);
  return {T.rotation(), T.translation(), block_velocity(sb), block_gyro_bias(sb), block_accel_bias(sb)};
}
}  // namespace

ImuFactorError ImuFactor::error(double const* const* parameters) const {
  const Vec15 r = raw_residual(parameters);
  ImuFactorError e;
  e.rotation_deg = r.head<3>().norm() * 180.0 / M_PI;
  e.velocity_mps = r.segment<3>(3).norm();
  e.position_m = r.segment<3>(6).norm();
  e.chi2 = (sqrt_info_ * r).squaredNorm();
  return e;
}

Vec15 ImuFactor::raw_residual(double const* const* parameters) const {
  const ImuState si = unpack(parameters[0], parameters[1]);
  const ImuState sj = unpack(parameters[2], parameters[3]);
  const auto& pi = *preint_;
  const double dt = pi.dt();
  const Vec3 g = pi.noise().gravity_w();
  Vec15 r;
  r.segment<3>(0) = so3::log(Mat3(pi.corrected_dR(si.bg).transpose() * si.R.transpose() * sj.R));
  r.segment<3>(3) = si.R.transpose() * (sj.v - si.v - g * dt) - pi.corrected_dv(si.bg, si.ba);
  r.segment<3>(6) = si.R.transpose() * (sj.p - si.p - si.v * dt - 0.5 * g * dt * dt) - pi.corrected_dp(si.bg, si.ba);
  r.segment<3>(9) = sj.bg - si.bg;
  r.segment<3>(12) = sj.ba - si.ba;
  return r;
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const ImuState si = unpack(parameters[0], parameters[1]);
  const ImuState sj = unpack(parameters[2], parameters[3]);
  const auto& pi = *preint_;
  const double dt = pi.dt();
  const Vec3 g = pi.noise().gravity_w();
  const Vec3 dbg = si.bg - pi.bg_lin();

  const Mat3 dR_c = pi.corrected_dR(si.bg);
  const Mat3 RiT = si.R.transpose();
  const Mat3 E = dR_c.transpose() * RiT * sj.R;
  const Vec3 rR = so3::log(E);
  const Vec3 v_term = RiT * (sj.v - si.v - g * dt);
  const Vec3 p_term = RiT * (sj.p - si.p - si.v * dt - 0.5 * g * dt * dt);

  Vec15 r;
  r.segment<3>(0) = rR;
  r.segment<3>(3) = v_term - pi.corrected_dv(si.bg, si.ba);
  r.segment<3>(6) = p_term - pi.corrected_dp(si.bg, si.ba);
  r.segment<3>(9) = sj.bg - si.bg;
  r.segment<3>(12) = sj.ba - si.ba;
  Eigen::Map<Vec15> res(residuals);
  res = sqrt_info_ * r;
  if (!jacobians) return true;

  const Mat3 Jr_inv = so3::right_jacobian_inv(rR);
  // Tangent Jacobians with respect to delta = (v, omega) for poses (parameter_blocks.hpp).
  if (jacobians[0]) {
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(0, 3) = -Jr_inv * sj.R.transpose() * si.R;
    J.block<3, 3>(3, 3) = hat(v_term);
    J.block<3, 3>(6, 0) = -Mat3::Identity();
    J.block<3, 3>(6, 3) = hat(p_term);
    lift_pose_jacobian(sqrt_info_ * J, parameters[0], jacobians[0]);
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 15, 9> J = Eigen::Matrix<double, 15, 9>::Zero();
    J.block<3, 3>(0, 3) = -Jr_inv * E.transpose() * so3::right_jacobian(pi.J_R_bg() * dbg) * pi.J_R_bg();
    J.block<3, 3>(3, 0) = -RiT;
    J.block<3, 3>(3, 3) = -pi.J_v_bg();
    J.block<3, 3>(3, 6) = -pi.J_v_ba();
    J.block<3, 3>(6, 0) = -RiT * dt;
    J.block<3, 3>(6, 3) = -pi.J_p_bg();
    J.block<3, 3>(6, 6) = -pi.J_p_ba();
    J.block<3, 3>(9, 3) = -Mat3::Identity();
    J.block<3, 3>(12, 6) = -Mat3::Identity();
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> out(jacobians[1]);
    out = sqrt_info_ * J;
  }
  if (jacobians[2]) {
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(0, 3) = Jr_inv;
    J.block<3, 3>(6, 0) = RiT * sj.R;
    lift_pose_jacobian(sqrt_info_ * J, parameters[2], jacobians[2]);
  }
  if (jacobians[3]) {
    Eigen::Matrix<double, 15, 9> J = Eigen::Matrix<double, 15, 9>::Zero();
    J.block<3, 3>(3, 0) = RiT;
    J.block<3, 3>(9, 3) = Mat3::Identity();
    J.block<3, 3>(12, 6) = Mat3::Identity();
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> out(jacobians[3]);
    out = sqrt_info_ * J;
  }
  return true;
}

}  // namespace vti::backend
