// Every SO(3)/SE(3) function against a numeric derivative or an independent construction
// (the matrix exponential of the twist), at small, moderate and near-pi angles.
#include <gtest/gtest.h>

#include <functional>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "core/geometry/lie.hpp"
#include "tests/support/test_support.hpp"

namespace vti {
namespace {

using test::jacobians_match;
using test::numeric_jacobian;
using Eigen::VectorXd;

std::vector<Vec3> test_rotations() {
  return {Vec3(0, 0, 0),           Vec3(1e-9, -2e-9, 5e-10), Vec3(1e-5, 2e-5, -1e-5), Vec3(0.1, -0.2, 0.3),
          Vec3(-0.7, 0.4, 1.1),    Vec3(1.5, -1.0, 0.5),     Vec3(0, 0, 3.1),         Vec3(1.7, 1.7, -1.7)};
}

std::vector<Vec6> test_twists() {
  std::vector<Vec6> out;
  const std::vector<Vec3> v = {Vec3(0.3, -0.2, 0.5), Vec3(-1.0, 2.0, 0.1), Vec3(0.8, 0.4, -0.6), Vec3(0.0, 0.0, 0.0)};
  int i = 0;
  for (const Vec3& w : test_rotations()) {
    Vec6 xi;
    xi << v[i++ % v.size()], w;
    out.push_back(xi);
  }
  return out;
}

// A rotation angle just under pi stays on the principal branch, so log(exp(w)) = w holds there.
TEST(So3, ExpLogRoundTrip) {
  for (const Vec3& w : test_rotations()) {
    EXPECT_LT((so3::log(so3::exp(w)) - w).norm(), 1e-9) << w.transpose();
    EXPECT_LT((so3::exp(w) - Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Vec3::UnitX()).toRotationMatrix()).norm(), 1e-12);
  }
}

TEST(So3, HatVee) {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.5, 0.7, 0.1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((vee(hat(a)) - a).norm(), 1e-15);
}

TEST(So3, LogNearPiAndIdentity) {
  const Vec3 axis = Vec3(1, 2, -1).normalized();
  const Vec3 w = axis * (M_PI - 1e-7);
  EXPECT_NEAR(so3::log(so3::exp(w)).norm(), M_PI - 1e-7, 1e-9);
  EXPECT_NEAR(so3::angle(so3::exp(w)), M_PI - 1e-7, 1e-9);
  EXPECT_LT(so3::log(Mat3::Identity()).norm(), 1e-15);
  // Both quaternion signs give the same rotation and the same log.
  const Quat q = so3::exp_quat(Vec3(0.2, 0.1, -0.3));
  Quat neg;
  neg.coeffs() = -q.coeffs();
  EXPECT_LT((so3::log(q) - so3::log(neg)).norm(), 1e-14);
}

TEST(So3, RightJacobianIsTheDerivativeOfExp) {
  for (const Vec3& w : test_rotations()) {
    const Mat3 R0t = so3::exp(w).transpose();
    auto f = [&](const VectorXd& d) -> VectorXd { return so3::log(R0t * so3::exp(w + d)); };
    EXPECT_TRUE(jacobians_match(so3::right_jacobian(w), numeric_jacobian(f, VectorXd::Zero(3)), 1e-6)) << w.transpose();
  }
}

TEST(So3, LeftJacobianIsTheDerivativeOfExp) {
  for (const Vec3& w : test_rotations()) {
    const Mat3 R0t = so3::exp(w).transpose();
    auto f = [&](const VectorXd& d) -> VectorXd { return so3::log(so3::exp(w + d) * R0t); };
    EXPECT_TRUE(jacobians_match(so3::left_jacobian(w), numeric_jacobian(f, VectorXd::Zero(3)), 1e-6)) << w.transpose();
    EXPECT_LT((so3::left_jacobian(w) - so3::exp(w) * so3::right_jacobian(w)).norm(), 1e-10);
  }
}

TEST(So3, InverseJacobiansAreTheDerivativesOfLog) {
  for (const Vec3& w : test_rotations()) {
    const Mat3 R = so3::exp(w);
    auto f_right = [&](const VectorXd& d) -> VectorXd { return so3::log(R * so3::exp(d)); };
    auto f_left = [&](const VectorXd& d) -> VectorXd { return so3::log(so3::exp(d) * R); };
    const VectorXd x0 = VectorXd::Zero(3);
    EXPECT_TRUE(jacobians_match(so3::right_jacobian_inv(w), numeric_jacobian(f_right, x0), 1e-5)) << w.transpose();
    EXPECT_TRUE(jacobians_match(so3::left_jacobian_inv(w), numeric_jacobian(f_left, x0), 1e-5)) << w.transpose();
    EXPECT_LT((so3::right_jacobian(w) * so3::right_jacobian_inv(w) - Mat3::Identity()).norm(), 1e-9);
    EXPECT_LT((so3::left_jacobian(w) * so3::left_jacobian_inv(w) - Mat3::Identity()).norm(), 1e-9);
  }
}

TEST(So3, InverseAndAdjointDerivatives) {
  for (const Vec3& w : test_rotations()) {
    const Mat3 R = so3::exp(w);
    // (R Exp(d))^-1 = R^-1 Exp(-R d): right-perturbation derivative of inversion is -R.
    auto f_inv = [&](const VectorXd& d) -> VectorXd { return so3::log(R * (R * so3::exp(d)).transpose()); };
    EXPECT_TRUE(jacobians_match(-R, numeric_jacobian(f_inv, VectorXd::Zero(3)), 1e-6));
    // The SO(3) adjoint is R itself: R Exp(d) R^T = Exp(R d).
    auto f_adj = [&](const VectorXd& d) -> VectorXd { return so3::log(R * so3::exp(d) * R.transpose()); };
    EXPECT_TRUE(jacobians_match(R, numeric_jacobian(f_adj, VectorXd::Zero(3)), 1e-6));
  }
}

Eigen::Matrix4d twist_matrix(const Vec6& xi) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = hat(xi.tail<3>());
  X.topRightCorner<3, 1>() = xi.head<3>();
  return X;
}

SE3 exp6(const VectorXd& xi) { return SE3::exp(Vec6(xi)); }

TEST(Se3, ExpIsTheMatrixExponentialWithTranslationFirst) {
  for (const Vec6& xi : test_twists()) {
    const Eigen::Matrix4d expected = twist_matrix(xi).exp();
    EXPECT_LT((SE3::exp(xi).matrix() - expected).norm(), 1e-9) << xi.transpose();
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-8) << xi.transpose();
  }
}

TEST(Se3, ActionInverseCompositionAndMatrix) {
  const SE3 A = SE3::exp((Vec6() << 0.1, 0.2, -0.3, 0.4, -0.2, 0.9).finished());
  const SE3 B = SE3::exp((Vec6() << -1.0, 0.5, 2.0, -0.3, 0.6, 0.2).finished());
  const Vec3 p(0.3, -2.0, 4.0);
  EXPECT_LT(((A * B) * p - A * (B * p)).norm(), 1e-12);
  EXPECT_LT((A.inverse() * (A * p) - p).norm(), 1e-12);
  EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).norm(), 1e-12);
  EXPECT_LT((SE3::from_matrix(A.matrix()).matrix() - A.matrix()).norm(), 1e-12);
  EXPECT_LT((A.matrix3x4() - A.matrix().topRows<3>()).norm(), 0.0 + 1e-15);
}

TEST(Se3, RightAndLeftJacobiansAreTheDerivativesOfExp) {
  for (const Vec6& xi : test_twists()) {
    const SE3 T0i = SE3::exp(xi).inverse();
    auto f_right = [&](const VectorXd& d) -> VectorXd { return (T0i * exp6(xi + d)).log(); };
    auto f_left = [&](const VectorXd& d) -> VectorXd { return (exp6(xi + d) * T0i).log(); };
    const VectorXd x0 = VectorXd::Zero(6);
    EXPECT_TRUE(jacobians_match(se3::right_jacobian(xi), numeric_jacobian(f_right, x0), 1e-6)) << xi.transpose();
    EXPECT_TRUE(jacobians_match(se3::left_jacobian(xi), numeric_jacobian(f_left, x0), 1e-6)) << xi.transpose();
  }
}

TEST(Se3, InverseJacobiansAreTheDerivativesOfLog) {
  for (const Vec6& xi : test_twists()) {
    const SE3 T = SE3::exp(xi);
    auto f_right = [&](const VectorXd& d) -> VectorXd { return (T * exp6(d)).log(); };
    auto f_left = [&](const VectorXd& d) -> VectorXd { return (exp6(d) * T).log(); };
    const VectorXd x0 = VectorXd::Zero(6);
    EXPECT_TRUE(jacobians_match(se3::right_jacobian_inv(xi), numeric_jacobian(f_right, x0), 1e-5)) << xi.transpose();
    EXPECT_TRUE(jacobians_match(se3::left_jacobian_inv(xi), numeric_jacobian(f_left, x0), 1e-5)) << xi.transpose();
    EXPECT_LT((se3::right_jacobian(xi) * se3::right_jacobian_inv(xi) - Mat6::Identity()).norm(), 1e-8);
    EXPECT_LT((se3::left_jacobian(xi) * se3::left_jacobian_inv(xi) - Mat6::Identity()).norm(), 1e-8);
  }
}

TEST(Se3, AdjointMapsRightToLeftPerturbations) {
  for (const Vec6& xi : test_twists()) {
    const SE3 T = SE3::exp(xi);
    auto f = [&](const VectorXd& d) -> VectorXd { return (T * exp6(d) * T.inverse()).log(); };
    EXPECT_TRUE(jacobians_match(T.adjoint(), numeric_jacobian(f, VectorXd::Zero(6)), 1e-6)) << xi.transpose();
    // Exact at finite size too.
    const Vec6 d = (Vec6() << 0.2, -0.1, 0.3, 0.5, 0.1, -0.4).finished();
    EXPECT_LT(((T * SE3::exp(d) * T.inverse()).matrix() - SE3::exp(T.adjoint() * d).matrix()).norm(), 1e-12);
  }
}

TEST(Se3, InverseDerivativeIsMinusAdjoint) {
  for (const Vec6& xi : test_twists()) {
    const SE3 T = SE3::exp(xi);
    // (T Exp(d))^-1 = T^-1 Exp(-Adj(T) d), measured as a right perturbation of T^-1.
    auto f = [&](const VectorXd& d) -> VectorXd { return (T * (T * exp6(d)).inverse()).log(); };
    EXPECT_TRUE(jacobians_match(-T.adjoint(), numeric_jacobian(f, VectorXd::Zero(6)), 1e-6)) << xi.transpose();
  }
}

// The small-angle series and the closed forms must agree where one hands over to the other:
// each side, extrapolated linearly to the threshold, gives the same matrix.
TEST(Se3, JacobiansAreContinuousAcrossTheSeriesThreshold) {
  const Vec3 axis = Vec3(0.3, -0.8, 0.5).normalized();
  const Vec3 v(0.7, -1.2, 0.4);
  auto at = [&](double t) {
    Vec6 xi;
    xi << v, axis * t;
    return xi;
  };
  using Fn = std::function<Eigen::MatrixXd(const Vec6&)>;
  const std::vector<std::pair<const char*, Fn>> fns = {
      {"se3 Jl", [](const Vec6& x) { return Eigen::MatrixXd(se3::left_jacobian(x)); }},
      {"se3 Jl^-1", [](const Vec6& x) { return Eigen::MatrixXd(se3::left_jacobian_inv(x)); }},
      {"so3 Jl", [](const Vec6& x) { return Eigen::MatrixXd(so3::left_jacobian(Vec3(x.tail<3>()))); }},
      {"so3 Jl^-1", [](const Vec6& x) { return Eigen::MatrixXd(so3::left_jacobian_inv(Vec3(x.tail<3>()))); }}};
  for (double t0 : {1e-8, 0.1}) {
    const double e = 1e-6 * t0;
    for (const auto& [name, f] : fns) {
      const Eigen::MatrixXd below = 2 * f(at(t0 - e)) - f(at(t0 - 2 * e));
      const Eigen::MatrixXd above = 2 * f(at(t0 + e)) - f(at(t0 + 2 * e));
      EXPECT_LT((below - above).norm(), 1e-10) << name << " at " << t0;
    }
  }
}

TEST(Se3, PointActionDerivativeFollowsTheTangentOrder) {
  const SE3 T = SE3::exp((Vec6() << 0.4, -0.3, 0.2, 0.3, 0.8, -0.5).finished());
  const Vec3 p(1.0, -2.0, 3.0);
  auto f = [&](const VectorXd& d) -> VectorXd { return T * exp6(d) * p; };
  Eigen::Matrix<double, 3, 6> J;
  J << T.rotation(), -T.rotation() * hat(p);  // (v, omega)
  EXPECT_TRUE(jacobians_match(J, numeric_jacobian(f, VectorXd::Zero(6)), 1e-6));
}

}  // namespace
}  // namespace vti
