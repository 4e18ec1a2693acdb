// Numeric-vs-analytic Jacobians of every backend residual, perturbing poses through the
// PoseManifold; plus value checks at the true state and a small Ceres solve.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include "core/backend/imu_factor.hpp"
#include "core/backend/inverse_depth_prior_factor.hpp"
#include "core/backend/state_prior_factor.hpp"
#include "tests/backend/factor_test_util.hpp"
#include "tests/imu/synthetic_motion.hpp"

namespace vti::backend {
namespace {

using test::check_cost_jacobians;
using test::to_vec;

std::shared_ptr<imu::Preintegration> make_preint(const vti::test::SyntheticMotion& m, double ti, double tj,
                                                 const Vec3& bg_lin, const Vec3& ba_lin) {
  const auto stream = m.samples(0.0, tj + 0.1, 200.0);
  return std::make_shared<imu::Preintegration>(
      imu::preintegrate(stream, static_cast<Timestamp>(ti * 1e9), static_cast<Timestamp>(tj * 1e9), bg_lin, ba_lin,
                        imu::ImuNoise{}));
}

std::vector<double> speed_bias(const Vec3& v, const Vec3& bg, const Vec3& ba) {
  std::vector<double> sb(9);
  speed_bias_to_block(v, bg, ba, sb.data());
  return sb;
}

TEST(ImuFactor, ZeroResidualAtTrueStates) {
  const vti::test::SyntheticMotion m;
  const double ti = 0.5, tj = 1.5;
  ImuFactor f(make_preint(m, ti, tj, Vec3::Zero(), Vec3::Zero()));
  auto pi = to_vec(se3_to_block(m.pose(ti))), pj = to_vec(se3_to_block(m.pose(tj)));
  auto si = speed_bias(m.velocity(ti), Vec3::Zero(), Vec3::Zero());
  auto sj = speed_bias(m.velocity(tj), Vec3::Zero(), Vec3::Zero());
  const double* params[] = {pi.data(), si.data(), pj.data(), sj.data()};
  const Vec15 r = f.raw_residual(params);
  EXPECT_LT(r.segment<3>(0).norm(), 2e-5);
  EXPECT_LT(r.segment<3>(3).norm(), 2e-4);
  EXPECT_LT(r.segment<3>(6).norm(), 2e-4);
  EXPECT_LT(r.tail<6>().norm(), 1e-15);
  // Whitened: the information is the inverse covariance (sqrt_info^T sqrt_info * Cov = I).
  Mat15 cov = Mat15::Zero();
  cov.topLeftCorner<9, 9>() = f.preintegration().covariance();
  const auto& n = f.preintegration().noise();
  cov.block<3, 3>(9, 9) = Mat3::Identity() * n.gyro_random_walk * n.gyro_random_walk * 1.0;
  cov.block<3, 3>(12, 12) = Mat3::Identity() * n.accel_random_walk * n.accel_random_walk * 1.0;
  const Mat15 I = f.sqrt_information().transpose() * f.sqrt_information() * cov;
  EXPECT_LT((I - Mat15::Identity()).norm(), 1e-6);
}

TEST(ImuFactor, ErrorSummarisesTheRawResidual) {
  const vti::test::SyntheticMotion m;
  const double ti = 0.5, tj = 1.5;
  ImuFactor f(make_preint(m, ti, tj, Vec3::Zero(), Vec3::Zero()));
  // A state j off the truth in rotation, velocity and position.
  auto pi = to_vec(se3_to_block(m.pose(ti)));
  auto pj = to_vec(se3_to_block(m.pose(tj) * SE3(so3::exp(Vec3(0.01, 0, 0)), Vec3(0.05, -0.02, 0.01))));
  auto si = speed_bias(m.velocity(ti), Vec3::Zero(), Vec3::Zero());
  auto sj = speed_bias(m.velocity(tj) + Vec3(0.1, 0, 0), Vec3::Zero(), Vec3::Zero());
  const double* params[] = {pi.data(), si.data(), pj.data(), sj.data()};
  const Vec15 r = f.raw_residual(params);
  const ImuFactorError e = f.error(params);
  EXPECT_NEAR(e.rotation_deg, r.segment<3>(0).norm() * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(e.velocity_mps, r.segment<3>(3).norm(), 1e-12);
  EXPECT_NEAR(e.position_m, r.segment<3>(6).norm(), 1e-12);
  EXPECT_NEAR(e.chi2, (f.sqrt_information() * r).squaredNorm(), 1e-9 * e.chi2);
  EXPECT_GT(e.rotation_deg, 0.5);  // the 0.01 rad offset is seen
}

TEST(ImuFactor, JacobiansMatchNumeric) {
  const vti::test::SyntheticMotion m;
  const double ti = 0.7, tj = 1.4;
  const Vec3 bg_lin(0.002, -0.001, 0.003), ba_lin(0.02, -0.03, 0.01);
  ImuFactor f(make_preint(m, ti, tj, bg_lin, ba_lin));
  // Perturbed states so that every residual term (and the bias correction) is non-zero.
  const SE3 Ti = m.pose(ti) * SE3::exp((Vec6() << 0.05, -0.02, 0.03, 0.02, -0.03, 0.01).finished());
  const SE3 Tj = m.pose(tj) * SE3::exp((Vec6() << -0.04, 0.01, 0.02, -0.01, 0.02, 0.03).finished());
  auto pi = to_vec(se3_to_block(Ti)), pj = to_vec(se3_to_block(Tj));
  auto si = speed_bias(m.velocity(ti) + Vec3(0.1, -0.05, 0.02), bg_lin + Vec3(0.004, 0.002, -0.003),
                       ba_lin + Vec3(0.05, 0.02, -0.04));
  auto sj = speed_bias(m.velocity(tj) + Vec3(-0.03, 0.04, 0.01), bg_lin + Vec3(0.001, 0, 0.002),
                       ba_lin + Vec3(0.01, -0.02, 0.03));
  // Whitened residuals are ~1e3..1e5, so the tolerance is relative.
  EXPECT_TRUE(check_cost_jacobians(f, {pi, si, pj, sj}, {true, false, true, false}, 1e-3, 1e-5));
}

TEST(ImuFactor, CeresRecoversStateJFromStateI) {
  const vti::test::SyntheticMotion m;
  const double ti = 0.5, tj = 1.3;
  auto preint = make_preint(m, ti, tj, Vec3::Zero(), Vec3::Zero());
  auto pi = to_vec(se3_to_block(m.pose(ti)));
  auto pj = to_vec(se3_to_block(m.pose(tj) * SE3::exp((Vec6() << 0.3, -0.2, 0.1, 0.1, -0.05, 0.08).finished())));
  auto si = speed_bias(m.velocity(ti), Vec3::Zero(), Vec3::Zero());
  auto sj = speed_bias(m.velocity(tj) + Vec3(0.2, 0.1, -0.1), Vec3::Zero(), Vec3::Zero());
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  PoseManifold manifold;
  problem.AddResidualBlock(new ImuFactor(preint), nullptr, pi.data(), si.data(), pj.data(), sj.data());
  problem.SetManifold(pi.data(), &manifold);
  problem.SetManifold(pj.data(), &manifold);
  problem.SetParameterBlockConstant(pi.data());
  problem.SetParameterBlockConstant(si.data());
  ceres::Solver::Options so;
  so.max_num_iterations = 20;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  const SE3 Tj = block_to_se3(pj.data());
  EXPECT_LT((Tj.translation() - m.position(tj)).norm(), 1e-3) << summary.BriefReport();
  EXPECT_LT(so3::angle(Mat3(Tj.rotation().transpose() * m.rotation(tj))), 1e-4);
  EXPECT_LT((Eigen::Map<const Vec3>(sj.data()) - m.velocity(tj)).norm(), 1e-3);
}

TEST(StatePriorFactor, JacobiansMatchNumeric) {
  const SE3 T0(so3::exp(Vec3(0.2, -0.1, 1.0)), Vec3(1, 2, 3));
  StatePriorSigmas s;
  StatePriorFactor f(T0, Vec3(0.1, 0.2, 0.3), Vec3(0.01, 0, 0), Vec3(0, 0.1, 0), state_prior_sqrt_information(s, T0));
  auto p = to_vec(se3_to_block(T0 * SE3::exp((Vec6() << 0.1, 0.2, -0.1, 0.3, -0.2, 0.1).finished())));
  auto sb = speed_bias(Vec3(0.3, 0, -0.1), Vec3(0.02, 0.01, 0), Vec3(0.1, 0, 0.2));
  EXPECT_TRUE(check_cost_jacobians(f, {p, sb}, {true, false}, 1e-4, 1e-6));
}

TEST(StatePriorFactor, ZeroAtPriorAndYawWeightIsAboutWorldZ) {
  const SE3 T0(so3::exp(Vec3(0.4, -0.3, 0.7)), Vec3(1, 2, 3));
  StatePriorSigmas s;
  s.yaw = 1e-3;
  s.roll_pitch = 1.0;
  StatePriorFactor f(T0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), state_prior_sqrt_information(s, T0));
  auto p = to_vec(se3_to_block(T0));
  auto sb = speed_bias(Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  const double* params[] = {p.data(), sb.data()};
  Eigen::Matrix<double, 15, 1> r;
  f.Evaluate(params, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  // A world-yaw rotation is penalised with the yaw sigma, a world-roll one with roll_pitch.
  auto rot_res = [&](const Vec3& axis_w) {
    const SE3 T(Mat3(so3::exp(axis_w * 0.01) * T0.rotation()), T0.translation());
    auto q = to_vec(se3_to_block(T));
    const double* pp[] = {q.data(), sb.data()};
    Eigen::Matrix<double, 15, 1> rr;
    f.Evaluate(pp, rr.data(), nullptr);
    return rr.segment<3>(3).norm();
  };
  EXPECT_NEAR(rot_res(Vec3::UnitZ()), 0.01 / 1e-3, 0.1);
  EXPECT_NEAR(rot_res(Vec3::UnitX()), 0.01, 1e-3);
}

TEST(PosePriorFactor, JacobiansMatchNumeric) {
  const SE3 T0(so3::exp(Vec3(-0.5, 0.3, 0.2)), Vec3(-1, 0, 2));
  Mat6 W = Mat6::Identity() * 10.0;
  W(0, 1) = 2.0;
  PosePriorFactor f(T0, W);
  auto p = to_vec(se3_to_block(T0 * SE3::exp((Vec6() << 0.2, -0.1, 0.3, -0.4, 0.2, 0.5).finished())));
  EXPECT_TRUE(check_cost_jacobians(f, {p}, {true}, 1e-6, 1e-6));
}

TEST(InverseDepthPriorFactor, ValueAndJacobian) {
  InverseDepthPriorFactor f(0.25, 0.01);
  std::vector<double> rho = {0.3};
  const double* params[] = {rho.data()};
  double r;
  f.Evaluate(params, &r, nullptr);
  EXPECT_NEAR(r, 5.0, 1e-12);
  EXPECT_TRUE(check_cost_jacobians(f, {rho}, {false}, 1e-8, 1e-8));
  EXPECT_THROW(InverseDepthPriorFactor(0.2, 0.0), Error);
  EXPECT_THROW(InverseDepthPriorFactor(0.2, -1.0), Error);
}

}  // namespace
}  // namespace vti::backend
