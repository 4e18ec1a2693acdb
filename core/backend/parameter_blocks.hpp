#pragma once
// Parameter-block conventions shared by every Ceres cost function of the sliding window.
//
// Pose block (kPoseSize = 7 doubles): [tx ty tz qx qy qz qw] = T_w_b (body = IMU in world).
//   The quaternion is Hamilton, Eigen's storage order (x, y, z, w), unit norm.
//
// Pose manifold (PoseManifold): the SE(3) right perturbation of core/geometry/lie.hpp,
//   T_w_b [+] delta = T_w_b * Exp(delta),  delta = (v, omega) in R^6, v first.
//   To first order at delta = 0 this is   t <- t + R * v,   R <- R * Exp(omega),
//   i.e. both parts of the update are expressed in the BODY frame. Every analytic Jacobian in the
//   system is written with respect to this delta ("tangent Jacobian", r x 6).
//   Minus(T_a, T_b) = Log(T_b^-1 * T_a).
//
// Ceres 2.1 asks cost functions for Jacobians with respect to the ambient 7-vector and multiplies
// them by PlusJacobian (7x6). We do not use the "[J | 0] + fake identity PlusJacobian" trick:
// PlusJacobian is the true derivative, and cost functions convert their tangent Jacobian with
// lift_pose_jacobian(), which multiplies by the left inverse of PlusJacobian (= MinusJacobian at
// the point). Then J_ambient * PlusJacobian == J_tangent exactly, and the manifold passes Ceres'
// own consistency checks and numeric tests.
//
// Speed-bias block (kSpeedBiasSize = 9 doubles): [v_w (3), b_g (3), b_a (3)], Euclidean (no
//   manifold): v_w the body velocity in the world, b_g gyro bias [rad/s], b_a accel bias [m/s^2].
//   Bias convention: true = measured - bias.
#include <ceres/manifold.h>

#include <Eigen/Core>

#include "core/geometry/lie.hpp"

namespace vti::backend {

constexpr int kPoseSize = 7;
constexpr int kPoseTangentSize = 6;
constexpr int kSpeedBiasSize = 9;

using PoseBlock = Eigen::Matrix<double, kPoseSize, 1>;
using SpeedBiasBlock = Eigen::Matrix<double, kSpeedBiasSize, 1>;

/// SE3 -> 7 doubles [t, q(x,y,z,w)].
void se3_to_block(const SE3& T, double* block);
PoseBlock se3_to_block(const SE3& T);
/// 7 doubles -> SE3 (the quaternion is normalised).
SE3 block_to_se3(const double* block);

/// Speed-bias block helpers.
void speed_bias_to_block(const Vec3& v_w, const Vec3& b_g, const Vec3& b_a, double* block);
inline Eigen::Map<const Vec3> block_velocity(const double* sb) { return Eigen::Map<const Vec3>(sb); }
inline Eigen::Map<const Vec3> block_gyro_bias(const double* sb) { return Eigen::Map<const Vec3>(sb + 3); }
inline Eigen::Map<const Vec3> block_accel_bias(const double* sb) { return Eigen::Map<const Vec3>(sb + 6); }

/// 7x6 derivative of Plus(x, delta) with respect to delta at delta = 0 (row-major).
Eigen::Matrix<double, 7, 6, Eigen::RowMajor> pose_plus_jacobian(const double* pose);
/// 6x7 left inverse of pose_plus_jacobian (= derivative of Minus(y, x) w.r.t. y at y = x).
Eigen::Matrix<double, 6, 7, Eigen::RowMajor> pose_minus_jacobian(const double* pose);

/// Converts a tangent Jacobian (rows x 6, w.r.t. delta = (v, omega)) into the ambient Jacobian
/// (rows x 7) that Ceres expects, writing into a row-major buffer `ambient` (rows*7 doubles).
void lift_pose_jacobian(const Eigen::Ref<const Eigen::MatrixXd>& tangent, const double* pose, double* ambient);
/// The reverse, for tests and marginalisation: J_tangent = J_ambient * PlusJacobian.
Eigen::MatrixXd tangent_pose_jacobian(const Eigen::Ref<const Eigen::MatrixXd>& ambient, const double* pose);

/// T [+] delta on raw 7-vectors (used by tests' numeric Jacobians).
PoseBlock pose_plus(const PoseBlock& x, const Vec6& delta);
/// Log(T_b^-1 T_a) on raw 7-vectors.
Vec6 pose_minus(const PoseBlock& a, const PoseBlock& b);

/// The SE(3) right-perturbation manifold described above.
class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  /// Ceres calls this for every residual block and evaluation; its default builds the 7x6
  /// PlusJacobian in a heap buffer and multiplies with dynamic sizes. Here: fixed sizes, no heap.
  bool RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix,
                                   double* tangent_matrix) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace vti::backend
