// Preintegration against exact synthetic motion, bias Jacobians against numeric re-integration,
// covariance sanity and a Monte-Carlo check of the covariance.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "core/imu/interpolation.hpp"
#include "core/imu/preintegration.hpp"
#include "tests/imu/synthetic_motion.hpp"
#include "tests/support/test_support.hpp"

namespace vti::imu {
namespace {

using test::SyntheticMotion;

struct Errors {
  double rot, vel, pos;
};

Errors relative_motion_error(const SyntheticMotion& m, const Preintegration& p, double ti, double tj) {
  const Mat3 Ri = m.rotation(ti), Rj = m.rotation(tj);
  const Vec3 g(0, 0, -m.g);
  const double dt = tj - ti;
  const Mat3 dR_true = Ri.transpose() * Rj;
  const Vec3 dv_true = Ri.transpose() * (m.velocity(tj) - m.velocity(ti) - g * dt);
  const Vec3 dp_true = Ri.transpose() * (m.position(tj) - m.position(ti) - m.velocity(ti) * dt - 0.5 * g * dt * dt);
  return {so3::angle(Mat3(p.dR().transpose() * dR_true)), (p.dv() - dv_true).norm(), (p.dp() - dp_true).norm()};
}

ImuNoise test_noise() {
  ImuNoise n;
  n.gravity_magnitude = 9.81;
  return n;
}

TEST(Preintegration, MatchesNoiseFreeSyntheticMotionOver5s) {
  const SyntheticMotion m;
  const auto stream = m.samples(0.0, 6.0, 200.0);
  for (double T : {1.0, 3.0, 5.0}) {
    const Timestamp t0 = 500'000'000, t1 = t0 + static_cast<Timestamp>(T * 1e9);
    const auto p = preintegrate(stream, t0, t1, Vec3::Zero(), Vec3::Zero(), test_noise());
    EXPECT_NEAR(p.dt(), T, 1e-12);
    const Errors e = relative_motion_error(m, p, ns_to_sec(t0), ns_to_sec(t1));
    // Second-order scheme at 200 Hz: errors ~ T * dt^2 * (motion derivatives).
    EXPECT_LT(e.rot, 2e-5) << "T=" << T;
    EXPECT_LT(e.vel, 2e-4) << "T=" << T;
    EXPECT_LT(e.pos, 2e-4) << "T=" << T;
    std::printf("T=%.0f s: rot %.2e rad, vel %.2e m/s, pos %.2e m\n", T, e.rot, e.vel, e.pos);
  }
}

TEST(Preintegration, ErrorShrinksQuadraticallyWithRate) {
  // A second-order scheme: doubling the rate divides the error by ~4 (first-order Euler: by 2).
  const SyntheticMotion m;
  const Timestamp t0 = 0, t1 = 3'000'000'000;
  const auto p200 = preintegrate(m.samples(0, 3, 200), t0, t1, Vec3::Zero(), Vec3::Zero(), test_noise());
  const auto p400 = preintegrate(m.samples(0, 3, 400), t0, t1, Vec3::Zero(), Vec3::Zero(), test_noise());
  const Errors e200 = relative_motion_error(m, p200, 0, 3), e400 = relative_motion_error(m, p400, 0, 3);
  EXPECT_GT(e200.pos / e400.pos, 3.0);
  EXPECT_GT(e200.rot / e400.rot, 3.0);
}

TEST(Preintegration, PredictReproducesStateAtImageStampsOffTheImuGrid) {
  // Image stamps that do not fall on IMU samples: the interval is cut by interpolation.
  const SyntheticMotion m;
  const auto stream = m.samples(0.0, 4.0, 200.0);
  const Timestamp ti = 1'002'345'678, tj = 3'417'654'321;
  const auto p = preintegrate(stream, ti, tj, Vec3::Zero(), Vec3::Zero(), test_noise());
  EXPECT_EQ(p.t_start(), ti);
  EXPECT_EQ(p.t_end(), tj);
  EXPECT_NEAR(p.dt(), ns_to_sec(tj - ti), 1e-15);
  SE3 Tj;
  Vec3 vj;
  p.predict(m.pose(ns_to_sec(ti)), m.velocity(ns_to_sec(ti)), Vec3::Zero(), Vec3::Zero(), &Tj, &vj);
  EXPECT_LT((Tj.translation() - m.position(ns_to_sec(tj))).norm(), 2e-4);
  EXPECT_LT((vj - m.velocity(ns_to_sec(tj))).norm(), 2e-4);
  EXPECT_LT(so3::angle(Mat3(Tj.rotation().transpose() * m.rotation(ns_to_sec(tj)))), 2e-5);
  // Chaining [ti, tk] and [tk, tj] gives the same relative rotation as one interval.
  const Timestamp tk = 2'111'111'111;
  const auto a = preintegrate(stream, ti, tk, Vec3::Zero(), Vec3::Zero(), test_noise());
  const auto b = preintegrate(stream, tk, tj, Vec3::Zero(), Vec3::Zero(), test_noise());
  EXPECT_LT(so3::angle(Mat3((a.dR() * b.dR()).transpose() * p.dR())), 1e-5);
}

TEST(Preintegration, BiasesAreRemovedByTheLinearisationPoint) {
  const SyntheticMotion m;
  const Vec3 bg(0.01, -0.02, 0.015), ba(0.1, -0.05, 0.08);
  const auto stream = m.samples(0.0, 3.0, 200.0, bg, ba);
  const auto p = preintegrate(stream, 0, 2'000'000'000, bg, ba, test_noise());
  const Errors e = relative_motion_error(m, p, 0, 2);
  EXPECT_LT(e.rot, 2e-5);
  EXPECT_LT(e.pos, 2e-4);
}

TEST(Preintegration, BiasJacobiansMatchNumericReintegration) {
  const SyntheticMotion m;
  const auto stream = m.samples(0.0, 3.0, 200.0);
  const Vec3 bg0(0.003, -0.002, 0.004), ba0(0.05, 0.02, -0.03);
  const auto base = preintegrate(stream, 100'000'000, 2'600'000'000, bg0, ba0, test_noise());
  // f(b) = [Log(dR(b0)^T dR(b)), dv(b), dp(b)] by full re-integration; b = [bg, ba].
  auto f = [&](const Eigen::VectorXd& b) {
    Preintegration q = base;
    q.repropagate(b.head<3>(), b.tail<3>());
    Eigen::VectorXd out(9);
    out.segment<3>(0) = so3::log(Mat3(base.dR().transpose() * q.dR()));
    out.segment<3>(3) = q.dv();
    out.segment<3>(6) = q.dp();
    return out;
  };
  Eigen::VectorXd b(6);
  b << bg0, ba0;
  const Eigen::MatrixXd Jn = test::numeric_jacobian(f, b, 1e-6);
  Eigen::MatrixXd Ja = Eigen::MatrixXd::Zero(9, 6);
  Ja.block<3, 3>(0, 0) = base.J_R_bg();
  Ja.block<3, 3>(3, 0) = base.J_v_bg();
  Ja.block<3, 3>(3, 3) = base.J_v_ba();
  Ja.block<3, 3>(6, 0) = base.J_p_bg();
  Ja.block<3, 3>(6, 3) = base.J_p_ba();
  EXPECT_TRUE(test::jacobians_match(Ja, Jn, 1e-6, 1e-5));
}

TEST(Preintegration, FirstOrderBiasCorrectionIsCloseToReintegration) {
  const SyntheticMotion m;
  const auto stream = m.samples(0.0, 3.0, 200.0);
  const auto p = preintegrate(stream, 0, 2'000'000'000, Vec3::Zero(), Vec3::Zero(), test_noise());
  const Vec3 bg(0.004, -0.003, 0.002), ba(0.03, 0.04, -0.02);
  Preintegration q = p;
  q.repropagate(bg, ba);
  const double rot_err = so3::angle(Mat3(p.corrected_dR(bg).transpose() * q.dR()));
  const double pos_err = (p.corrected_dp(bg, ba) - q.dp()).norm();
  const double pos_change = (q.dp() - p.dp()).norm();
  EXPECT_LT(rot_err, 1e-5);
  EXPECT_LT(pos_err, 0.02 * pos_change);  // second-order remainder only
  PreintegrationOptions opt;
  EXPECT_FALSE(p.needs_repropagation(bg, ba, opt));
  EXPECT_TRUE(p.needs_repropagation(bg + Vec3(0.02, 0, 0), ba, opt));
}

TEST(Preintegration, CovarianceIsSymmetricPsdAndGrows) {
  const SyntheticMotion m;
  const auto stream = m.samples(0.0, 3.0, 200.0);
  Preintegration p(0, Vec3::Zero(), Vec3::Zero(), test_noise());
  double last_trace = 0;
  const auto samples = samples_between(stream, 0, 2'000'000'000);
  for (size_t k = 0; k < samples.size(); ++k) {
    p.add(samples[k]);
    if (k % 20 != 0 || k == 0) continue;
    const Mat9& C = p.covariance();
    EXPECT_LT((C - C.transpose()).norm(), 1e-15 * std::max(1.0, C.norm()));
    Eigen::SelfAdjointEigenSolver<Mat9> es(C);
    EXPECT_GT(es.eigenvalues().minCoeff(), -1e-14 * es.eigenvalues().maxCoeff());
    EXPECT_GT(C.trace(), last_trace);
    last_trace = C.trace();
  }
  // Rotation noise after T: ~ sigma_g^2 T per axis.
  const double sg = test_noise().gyro_noise_density;
  EXPECT_NEAR(p.covariance()(0, 0), sg * sg * 2.0, 0.1 * sg * sg * 2.0);
}

TEST(Preintegration, CovarianceMatchesMonteCarlo) {
  // Noisy integrations (discrete std = density * sqrt(rate)) scatter as the covariance predicts.
  const SyntheticMotion m;
  ImuNoise noise = test_noise();
  noise.gyro_noise_density = 2e-3;
  noise.accel_noise_density = 2e-2;
  const double rate = 200.0;
  const Timestamp t1 = 1'000'000'000;
  const auto clean = preintegrate(m.samples(0, 1.2, rate), 0, t1, Vec3::Zero(), Vec3::Zero(), noise);
  const int runs = 300;
  Mat9 S = Mat9::Zero();
  for (int r = 0; r < runs; ++r) {
    const auto noisy = m.samples(0, 1.2, rate, Vec3::Zero(), Vec3::Zero(), noise.gyro_noise_density * std::sqrt(rate),
                                 noise.accel_noise_density * std::sqrt(rate), 100 + r);
    const auto q = preintegrate(noisy, 0, t1, Vec3::Zero(), Vec3::Zero(), noise);
    Vec9 e;
    e.segment<3>(0) = so3::log(Mat3(clean.dR().transpose() * q.dR()));
    e.segment<3>(3) = q.dv() - clean.dv();
    e.segment<3>(6) = q.dp() - clean.dp();
    S += e * e.transpose();
  }
  S /= runs;
  const Mat9& C = clean.covariance();
  // Sample variances of 300 runs are within ~20% (3 sigma ~ 25%); the midpoint scheme shares each
  // sample between two steps, which the per-step model treats as independent: allow 45%.
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(S(i, i) / C(i, i), 1.0, 0.45) << "diag " << i;
}

TEST(Preintegration, RejectsBadInput) {
  const SyntheticMotion m;
  const auto stream = m.samples(0.0, 1.0, 200.0);
  EXPECT_THROW(preintegrate(stream, 0, 2'000'000'000, Vec3::Zero(), Vec3::Zero(), test_noise()), Error);
  EXPECT_THROW(preintegrate(stream, 500, 500, Vec3::Zero(), Vec3::Zero(), test_noise()), Error);
  Preintegration p(0, Vec3::Zero(), Vec3::Zero(), test_noise());
  p.add(stream[0]);
  EXPECT_THROW(p.add(stream[0]), Error);
}

}  // namespace
}  // namespace vti::imu
