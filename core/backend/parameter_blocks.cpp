#include "core/backend/parameter_blocks.hpp"

namespace vti::backend {

void se3_to_block(const SE3& T, double* block) {
  const Vec3& t = T.translation();
  const Quat& q = T.so3();
  block[0] = t.x();
  block[1] = t.y();
  block[2] = t.z();
  block[3] = q.x();
  block[4] = q.y();
  block[5] = q.z();
  block[6] = q.w();
}

PoseBlock se3_to_block(const SE3& T) {
  PoseBlock b;
  se3_to_block(T, b.data());
  return b;
}

SE3 block_to_se3(const double* block) {
  // Quat(w, x, y, z) constructor order differs from the storage order.
  return SE3(Quat(block[6], block[3], block[4], block[5]), Vec3(block[0], block[1], block[2]));
}

void speed_bias_to_block(const Vec3& v_w, const Vec3& b_g, const Vec3& b_a, double* block) {
  for (int k = 0; k < 3; ++k) {
    block[k] = v_w[k];
    block[3 + k] = b_g[k];
    block[6 + k] = b_a[k];
  }
}

Eigen::Matrix<double, 7, 6, Eigen::RowMajor> pose_plus_jacobian(const double* pose) {
  const SE3 T = block_to_se3(pose);
  const Quat& q = T.so3();
  const Vec3 qv = q.vec();
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> J = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>::Zero();
  // t + R v: first order in v only (the omega term of Exp's translation is second order).
  J.block<3, 3>(0, 0) = T.rotation();
  // q (x) [omega/2, 1]: derivative of the product's (x, y, z, w) w.r.t. omega.
  J.block<3, 3>(3, 3) = 0.5 * (q.w() * Mat3::Identity() + hat(qv));
  J.block<1, 3>(6, 3) = -0.5 * qv.transpose();
  return J;
}

Eigen::Matrix<double, 6, 7, Eigen::RowMajor> pose_minus_jacobian(const double* pose) {
  const SE3 T = block_to_se3(pose);
  const Quat& q = T.so3();
  const Vec3 qv = q.vec();
  // The quaternion block of PlusJacobian, M, has orthogonal columns with M^T M = I/4, so its
  // left inverse is 4 M^T; the translation block is a rotation, inverted by its transpose.
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> J = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>::Zero();
  J.block<3, 3>(0, 0) = T.rotation().transpose();
  J.block<3, 3>(3, 3) = 2.0 * (q.w() * Mat3::Identity() - hat(qv));
  J.block<3, 1>(3, 6) = -2.0 * qv;
  return J;
}

void lift_pose_jacobian(const Eigen::Ref<const Eigen::MatrixXd>& tangent, const double* pose, double* ambient) {
  const Eigen::Matrix<double, 6, 7, Eigen::RowMajor> Jm = pose_minus_jacobian(pose);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> out(ambient, tangent.rows(), 7);
  out.noalias() = tangent * Jm;
}

Eigen::MatrixXd tangent_pose_jacobian(const Eigen::Ref<const Eigen::MatrixXd>& ambient, const double* pose) {
  return ambient * pose_plus_jacobian(pose);
}

PoseBlock pose_plus(const PoseBlock& x, const Vec6& delta) {
  return se3_to_block(block_to_se3(x.data()) * SE3::exp(delta));
}

Vec6 pose_minus(const PoseBlock& a, const PoseBlock& b) {
  return (block_to_se3(b.data()).inverse() * block_to_se3(a.data())).log();
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Vec6 d = Eigen::Map<const Vec6>(delta);
  se3_to_block(block_to_se3(x) * SE3::exp(d), x_plus_delta);
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J = pose_plus_jacobian(x);
  return true;
}

bool PoseManifold::RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix,
                                               double* tangent_matrix) const {
  const Eigen::Matrix<double, 7, 6, Eigen::RowMajor> J = pose_plus_jacobian(x);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> A(ambient_matrix, num_rows, 7);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> T(tangent_matrix, num_rows, 6);
  // Only the translation and rotation blocks of J are non-zero.
  T.leftCols<3>().noalias() = A.leftCols<3>() * J.topLeftCorner<3, 3>();
  T.rightCols<3>().noalias() = A.rightCols<4>() * J.bottomRightCorner<4, 3>();
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vec6> d(y_minus_x);
  d = (block_to_se3(x).inverse() * block_to_se3(y)).log();
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J = pose_minus_jacobian(x);
  return true;
}

}  // namespace vti::backend
