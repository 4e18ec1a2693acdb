#include "core/geometry/lie.hpp"

#include <cmath>

namespace vti {

Mat3 hat(const Vec3& w) {
  Mat3 W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

Vec3 vee(const Mat3& W) { return Vec3(W(2, 1), W(0, 2), W(1, 0)); }

namespace so3 {

Mat3 exp(const Vec3& w) { return exp_quat(w).toRotationMatrix(); }

Quat exp_quat(const Vec3& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double real, imag;
  if (theta < 1e-8) {
    // Taylor expansion of cos(theta/2) and sin(theta/2)/theta.
    real = 1.0 - theta2 / 8.0;
    imag = 0.5 - theta2 / 48.0;
  } else {
    real = std::cos(0.5 * theta);
    imag = std::sin(0.5 * theta) / theta;
  }
  Quat q(real, imag * w.x(), imag * w.y(), imag * w.z());
  return q.normalized();
}

Vec3 log(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest path: angle in [0, pi]
  const Vec3 v = q.vec();
  const double n = v.norm();
  if (n < 1e-10) {
    // 2 * atan(n/w)/n -> 2/w * (1 - n^2/(3 w^2))
    const double w = q.w();
    return (2.0 / w - (2.0 / 3.0) * n * n / (w * w * w)) * v;
  }
  const double angle = 2.0 * std::atan2(n, q.w());
  return angle / n * v;
}

Vec3 log(const Mat3& R) { return log(Quat(R)); }

Mat3 right_jacobian(const Vec3& w) { return left_jacobian(-w); }

Mat3 right_jacobian_inv(const Vec3& w) { return left_jacobian_inv(-w); }

// Coefficients of Jl(w) = I + A W + B W^2, in forms that stay accurate for small angles:
// 1 - cos(t) cancels catastrophically near 0, 2 sin^2(t/2) does not; t - sin(t) needs a series.
namespace {
double coeff_a(double t) {
  if (t < 1e-8) return 0.5;
  const double s = std::sin(0.5 * t) / (0.5 * t);
  return 0.5 * s * s;
}
double coeff_b(double t) {
  const double t2 = t * t;
  if (t < 0.1) return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  return (t - std::sin(t)) / (t2 * t);
}
// 1/t^2 - (1 + cos t) / (2 t sin t), the W^2 coefficient of Jl^-1.
double coeff_inv(double t) {
  const double t2 = t * t;
  if (t < 0.1) return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  return 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
}
}  // namespace

Mat3 left_jacobian(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = hat(w);
  return Mat3::Identity() + coeff_a(t) * W + coeff_b(t) * W * W;
}

Mat3 left_jacobian_inv(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = hat(w);
  return Mat3::Identity() - 0.5 * W + coeff_inv(t) * W * W;
}

double angle(const Mat3& R) { return log(R).norm(); }

}  // namespace so3

SE3 SE3::from_matrix(const Eigen::Matrix4d& T) {
  // Re-orthonormalise: files carry rotations rounded to a few digits.
  Eigen::JacobiSVD<Mat3> svd(T.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {
    Mat3 U = svd.matrixU();
    U.col(2) *= -1;
    R = U * svd.matrixV().transpose();
  }
  return SE3(R, T.topRightCorner<3, 1>());
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rotation();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

Eigen::Matrix<double, 3, 4> SE3::matrix3x4() const { return matrix().topRows<3>(); }

SE3 SE3::inverse() const {
  const Quat qi = q_.conjugate();
  return SE3(qi, -(qi * t_));
}

SE3 SE3::exp(const Vec6& xi) {
  const Vec3 v = xi.head<3>();
  const Vec3 w = xi.tail<3>();
  return SE3(so3::exp_quat(w), so3::left_jacobian(w) * v);
}

Vec6 SE3::log() const {
  Vec6 xi;
  const Vec3 w = so3::log(q_);
  xi.tail<3>() = w;
  xi.head<3>() = so3::left_jacobian_inv(w) * t_;
  return xi;
}

Mat6 SE3::adjoint() const {
  Mat6 A = Mat6::Zero();
  const Mat3 R = rotation();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = hat(t_) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

namespace se3 {

namespace {
// The Q block of the SE(3) left Jacobian (Barfoot, "State Estimation for Robotics", eq. 7.86):
// Q = V/2 + c1 (WV + VW + WVW) + c2 (WWV + VWW - 3WVW) + c3 (WVWW + WWVW), with V = hat(v),
// W = hat(w). Below t = 0.1 the coefficients come from their Taylor series, since the closed
// forms lose every digit to cancellation (c2's numerator is O(t^4) from O(1) terms).
Mat3 q_block(const Vec3& v, const Vec3& w) {
  const Mat3 V = hat(v), W = hat(w);
  const double t2 = w.squaredNorm();
  const double t = std::sqrt(t2);
  double c1, c2, c3;
  if (t < 0.1) {
    c1 = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    c2 = 1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0 + t2 * t2 / 120960.0;
  } else {
    const double s = std::sin(t), c = std::cos(t);
    c1 = (t - s) / (t2 * t);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * t - 3.0 * s + t * c) / (2.0 * t2 * t2 * t);
  }
  const Mat3 WV = W * V, VW = V * W, WVW = WV * W;
  return 0.5 * V + c1 * (WV + VW + WVW) + c2 * (W * WV + VW * W - 3.0 * WVW) + c3 * (WVW * W + W * WVW);
}
}  // namespace

Mat6 left_jacobian(const Vec6& xi) {
  const Vec3 v = xi.head<3>(), w = xi.tail<3>();
  Mat6 J = Mat6::Zero();
  const Mat3 Jl = so3::left_jacobian(w);
  J.topLeftCorner<3, 3>() = Jl;
  J.bottomRightCorner<3, 3>() = Jl;
  J.topRightCorner<3, 3>() = q_block(v, w);
  return J;
}

Mat6 right_jacobian(const Vec6& xi) { return left_jacobian(-xi); }

Mat6 left_jacobian_inv(const Vec6& xi) {
  const Vec3 v = xi.head<3>(), w = xi.tail<3>();
  const Mat3 Jli = so3::left_jacobian_inv(w);
  Mat6 J = Mat6::Zero();
  J.topLeftCorner<3, 3>() = Jli;
  J.bottomRightCorner<3, 3>() = Jli;
  J.topRightCorner<3, 3>() = -Jli * q_block(v, w) * Jli;
  return J;
}

Mat6 right_jacobian_inv(const Vec6& xi) { return left_jacobian_inv(-xi); }

}  // namespace se3

}  // namespace vti
