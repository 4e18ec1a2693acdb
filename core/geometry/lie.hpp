#pragma once
// SO(3) and SE(3) on Eigen types.
//
// Conventions (the same as Basalt/Sophus and the TUM/ASL file formats):
// - Quaternions are Hamilton, unit norm, q = w + xi + yj + zk. Eigen stores them (x, y, z, w);
//   TUM files list qx qy qz qw; ASL CSV files list qw qx qy qz.
// - A transform T_a_b maps coordinates in frame b to frame a: p_a = T_a_b * p_b.
//   T_w_b is the body pose in the world; T_b_c the camera in the body (IMU) frame.
// - Tangent vectors of SE(3) are ordered (translation, rotation): xi = (v, omega), and
//   exp(xi) = [Exp(omega), J_l(omega) v; 0, 1].
// - Perturbations are on the right unless a function says otherwise: T * Exp(delta).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vti {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

/// Skew-symmetric matrix: hat(a) * b = a x b.
Mat3 hat(const Vec3& w);
Vec3 vee(const Mat3& W);

namespace so3 {
/// Rodrigues' formula; exact for small angles via a series.
Mat3 exp(const Vec3& w);
Quat exp_quat(const Vec3& w);
/// Inverse of exp, angle in [0, pi].
Vec3 log(const Mat3& R);
Vec3 log(const Quat& q);
/// Right Jacobian: exp(w + dw) ~= exp(w) exp(Jr(w) dw).
Mat3 right_jacobian(const Vec3& w);
Mat3 right_jacobian_inv(const Vec3& w);
/// Left Jacobian: exp(w + dw) ~= exp(Jl(w) dw) exp(w). Jl(w) = Jr(-w).
Mat3 left_jacobian(const Vec3& w);
Mat3 left_jacobian_inv(const Vec3& w);
/// Geodesic angle of a rotation in radians, robust near 0 and pi.
double angle(const Mat3& R);
}  // namespace so3

/// A rigid transform stored as unit quaternion + translation.
class SE3 {
 public:
  SE3() : q_(Quat::Identity()), t_(Vec3::Zero()) {}
  SE3(const Quat& q, const Vec3& t) : q_(q.normalized()), t_(t) {}
  SE3(const Mat3& R, const Vec3& t) : q_(Quat(R).normalized()), t_(t) {}
  static SE3 from_matrix(const Eigen::Matrix4d& T);

  const Quat& so3() const { return q_; }
  Mat3 rotation() const { return q_.toRotationMatrix(); }
  const Vec3& translation() const { return t_; }
  Vec3& translation() { return t_; }
  void set_rotation(const Quat& q) { q_ = q.normalized(); }
  Eigen::Matrix4d matrix() const;
  Eigen::Matrix<double, 3, 4> matrix3x4() const;

  SE3 inverse() const;
  SE3 operator*(const SE3& o) const { return SE3(q_ * o.q_, t_ + q_ * o.t_); }
  Vec3 operator*(const Vec3& p) const { return q_ * p + t_; }

  /// Exp of xi = (v, omega).
  static SE3 exp(const Vec6& xi);
  Vec6 log() const;
  /// Adjoint: T * Exp(xi) * T^-1 = Exp(Adj(T) xi).
  Mat6 adjoint() const;
  /// No NaN or infinity in the rotation or the translation (a diverged solve produces them).
  bool all_finite() const { return t_.allFinite() && q_.coeffs().allFinite(); }

 private:
  Quat q_;
  Vec3 t_;
};

namespace se3 {
/// Right and left Jacobians of SE(3) for xi = (v, omega).
Mat6 right_jacobian(const Vec6& xi);
Mat6 left_jacobian(const Vec6& xi);
Mat6 right_jacobian_inv(const Vec6& xi);
Mat6 left_jacobian_inv(const Vec6& xi);
}  // namespace se3

}  // namespace vti
