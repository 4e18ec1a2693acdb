#include "core/backend/state_prior_factor.hpp"

namespace vti::backend {

Mat15 state_prior_sqrt_information(const StatePriorSigmas& s, const SE3& T_w_b0) {
  Mat15 W = Mat15::Zero();
  W.block<3, 3>(0, 0) = Mat3::Identity() / s.position;
  // The residual's rotation error is in the body frame; theta_w = R0 theta_b, and the world
  // axes carry the roll/pitch vs yaw distinction.
  const Vec3 inv_sigma_w(1.0 / s.roll_pitch, 1.0 / s.roll_pitch, 1.0 / s.yaw);
  W.block<3, 3>(3, 3) = inv_sigma_w.asDiagonal() * T_w_b0.rotation();
  W.block<3, 3>(6, 6) = Mat3::Identity() / s.velocity;
  W.block<3, 3>(9, 9) = Mat3::Identity() / s.gyro_bias;
  W.block<3, 3>(12, 12) = Mat3::Identity() / s.accel_bias;
  return W;
}

StatePriorFactor::StatePriorFactor(const SE3& T_w_b0, const Vec3& v_w0, const Vec3& bg0, const Vec3& ba0,
                                   const Mat15& sqrt_info)
    : T_w_b0_(T_w_b0), v0_(v_w0), bg0_(bg0), ba0_(ba0), sqrt_info_(sqrt_info) {}

bool StatePriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const SE3 T = block_to_se3(parameters[0]);
  const double* sb = parameters[1];
  Eigen::Matrix<double, 15, 1> r;
  r.segment<3>(0) = T.translation() - T_w_b0_.translation();
  const Vec3 rR = so3::log(Mat3(T_w_b0_.rotation().transpose() * T.rotation()));
  r.segment<3>(3) = rR;
  r.segment<3>(6) = block_velocity(sb) - v0_;
  r.segment<3>(9) = block_gyro_bias(sb) - bg0_;
  r.segment<3>(12) = block_accel_bias(sb) - ba0_;
  Eigen::Map<Eigen::Matrix<double, 15, 1>> res(residuals);
  res = sqrt_info_ * r;
  if (!jacobians) return true;
  if (jacobians[0]) {
    Eigen::Matrix<double, 15, 6> J = Eigen::Matrix<double, 15, 6>::Zero();
    J.block<3, 3>(0, 0) = T.rotation();  // t <- t + R v
    J.block<3, 3>(3, 3) = so3::right_jacobian_inv(rR);
    lift_pose_jacobian(sqrt_info_ * J, parameters[0], jacobians[0]);
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 15, 9> J = Eigen::Matrix<double, 15, 9>::Zero();
    J.block<9, 9>(6, 0).setIdentity();
    Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>> out(jacobians[1]);
    out = sqrt_info_ * J;
  }
  return true;
}

PosePriorFactor::PosePriorFactor(const SE3& T_w_b0, const Mat6& sqrt_info) : T_w_b0_(T_w_b0), sqrt_info_(sqrt_info) {}

bool PosePriorFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const SE3 T = block_to_se3(parameters[0]);
  Vec6 r;
  r.head<3>() = T.translation() - T_w_b0_.translation();
  const Vec3 rR = so3::log(Mat3(T_w_b0_.rotation().transpose() * T.rotation()));
  r.tail<3>() = rR;
  Eigen::Map<Vec6> res(residuals);
  res = sqrt_info_ * r;
  if (jacobians && jacobians[0]) {
    Mat6 J = Mat6::Zero();
    J.block<3, 3>(0, 0) = T.rotation();
    J.block<3, 3>(3, 3) = so3::right_jacobian_inv(rR);
    lift_pose_jacobian(sqrt_info_ * J, parameters[0], jacobians[0]);
  }
  return true;
}

}  // namespace vti::backend
