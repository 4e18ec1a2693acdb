// The pose manifold: Plus/Minus round trips, the true PlusJacobian, and the lift of tangent
// Jacobians to the ambient space Ceres expects.
#include <gtest/gtest.h>

#include "core/backend/parameter_blocks.hpp"
#include "tests/support/test_support.hpp"

namespace vti::backend {
namespace {

PoseBlock sample_pose() { return se3_to_block(SE3(so3::exp(Vec3(0.3, -1.2, 2.0)), Vec3(1.0, -2.0, 0.5))); }

TEST(PoseManifold, BlockRoundTrip) {
  const SE3 T(so3::exp(Vec3(0.1, 0.2, -0.3)), Vec3(4, 5, 6));
  const PoseBlock b = se3_to_block(T);
  const SE3 U = block_to_se3(b.data());
  EXPECT_LT((U.matrix() - T.matrix()).norm(), 1e-12);
  EXPECT_NEAR(b[6], T.so3().w(), 1e-15);  // qw last
}

TEST(PoseManifold, PlusMinusAreInverse) {
  PoseManifold man;
  const PoseBlock x = sample_pose();
  Vec6 d;
  d << 0.3, -0.1, 0.2, 0.4, -0.5, 0.25;
  PoseBlock y;
  man.Plus(x.data(), d.data(), y.data());
  Vec6 back;
  man.Minus(y.data(), x.data(), back.data());
  EXPECT_LT((back - d).norm(), 1e-10);
  // Plus is the right SE(3) perturbation of lie.hpp.
  const SE3 expect = block_to_se3(x.data()) * SE3::exp(d);
  EXPECT_LT((block_to_se3(y.data()).matrix() - expect.matrix()).norm(), 1e-12);
  // Minus(x, x) = 0.
  man.Minus(x.data(), x.data(), back.data());
  EXPECT_LT(back.norm(), 1e-12);
}

TEST(PoseManifold, FirstOrderUpdateIsInTheBodyFrame) {
  const PoseBlock x = sample_pose();
  const SE3 T = block_to_se3(x.data());
  Vec6 d = Vec6::Zero();
  d.head<3>() = Vec3(1e-6, 0, 0);
  const SE3 U = block_to_se3(pose_plus(x, d).data());
  EXPECT_LT((U.translation() - (T.translation() + T.rotation() * d.head<3>())).norm(), 1e-15);
}

TEST(PoseManifold, PlusJacobianMatchesNumeric) {
  PoseManifold man;
  const PoseBlock x = sample_pose();
  auto f = [&](const Eigen::VectorXd& d) {
    PoseBlock y;
    man.Plus(x.data(), d.data(), y.data());
    return Eigen::VectorXd(y);
  };
  const Eigen::MatrixXd Jn = test::numeric_jacobian(f, Eigen::VectorXd::Zero(6), 1e-6);
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> Ja;
  man.PlusJacobian(x.data(), Ja.data());
  EXPECT_TRUE(test::jacobians_match(Ja, Jn, 1e-8, 1e-6));
}

TEST(PoseManifold, MinusJacobianMatchesNumericAndInvertsPlusJacobian) {
  PoseManifold man;
  const PoseBlock x = sample_pose();
  auto f = [&](const Eigen::VectorXd& y) {
    Vec6 d;
    man.Minus(y.data(), x.data(), d.data());
    return Eigen::VectorXd(d);
  };
  // Derivative along the unit-quaternion sphere: perturb through Plus and compare the chain rule.
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> Jm;
  man.MinusJacobian(x.data(), Jm.data());
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> Jp;
  man.PlusJacobian(x.data(), Jp.data());
  EXPECT_LT((Jm * Jp - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-12);
  // Ambient numeric Jacobian of Minus in the translation part (no constraint there).
  const Eigen::MatrixXd Jn = test::numeric_jacobian(f, Eigen::VectorXd(x), 1e-6);
  EXPECT_TRUE(test::jacobians_match(Jm.leftCols(3), Jn.leftCols(3), 1e-8, 1e-6));
}

TEST(PoseManifold, LiftedJacobianReproducesTangentJacobian) {
  const PoseBlock x = sample_pose();
  Eigen::MatrixXd Jt = Eigen::MatrixXd::Random(4, 6);
  Eigen::Matrix<double, 4, 7, Eigen::RowMajor> Ja;
  lift_pose_jacobian(Jt, x.data(), Ja.data());
  EXPECT_LT((tangent_pose_jacobian(Ja, x.data()) - Jt).norm(), 1e-12);
}

TEST(PoseManifold, RightMultiplyByPlusJacobianEqualsTheProduct) {
  PoseManifold man;
  const PoseBlock x = sample_pose();
  const Eigen::Matrix<double, 8, 7, Eigen::RowMajor> A = Eigen::Matrix<double, 8, 7, Eigen::RowMajor>::Random();
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> Jp;
  man.PlusJacobian(x.data(), Jp.data());
  Eigen::Matrix<double, 8, 6, Eigen::RowMajor> T;
  ASSERT_TRUE(man.RightMultiplyByPlusJacobian(x.data(), 8, A.data(), T.data()));
  EXPECT_LT((T - A * Jp).norm(), 1e-12);
}

}  // namespace
}  // namespace vti::backend
