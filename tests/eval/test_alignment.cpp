#include "core/common/error.hpp"
#include "eval/alignment.hpp"
#include "eval/evaluate.hpp"
#include "tests/eval/eval_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace vti::eval {

static const SE3 kT(so3::exp_quat(Vec3(0.3, -0.2, 1.1)), Vec3(4.0, -2.0, 0.7));

TEST(EvalAlignment, UmeyamaRecoversARigidTransform) {
  const auto gt = from_tum_trajectory(test::helix(200));
  const auto est = from_tum_trajectory(test::transformed(test::helix(200), kT.inverse()));
  const Alignment a = umeyama(est.positions(), gt.positions(), false);
  EXPECT_TRUE(a.R.isApprox(kT.rotation(), 1e-9));
  EXPECT_TRUE(a.t.isApprox(kT.translation(), 1e-9));
  EXPECT_EQ(a.scale, 1.0);
  EXPECT_NEAR(a.R.determinant(), 1.0, 1e-12);
}

TEST(EvalAlignment, Sim3RecoversScale) {
  Trajectory scaled = test::helix(150);
  for (auto& p : scaled) p.T_w_b.translation() *= 0.25;
  const auto gt = from_tum_trajectory(test::helix(150));
  const auto est = from_tum_trajectory(test::transformed(scaled, kT));
  const Alignment a = umeyama(est.positions(), gt.positions(), true);
  EXPECT_NEAR(a.scale, 4.0, 1e-9);
  auto aligned = est;
  apply_alignment(a, &aligned);
  for (size_t i = 0; i < gt.size(); ++i) EXPECT_LT((aligned.poses[i].t - gt.poses[i].t).norm(), 1e-9);
}

TEST(EvalAlignment, PositionYawRecoversYawAndTranslationOnly) {
  const SE3 T_yaw(so3::exp_quat(Vec3(0, 0, 0.8)), Vec3(1.0, 2.0, -3.0));
  const auto gt = from_tum_trajectory(test::helix(120));
  const auto est = from_tum_trajectory(test::transformed(test::helix(120), T_yaw.inverse()));
  const Alignment a = align_position_yaw(est.positions(), gt.positions());
  EXPECT_TRUE(a.R.isApprox(T_yaw.rotation(), 1e-9));
  EXPECT_TRUE(a.t.isApprox(T_yaw.translation(), 1e-9));
  // A roll/pitch error is not removed by a 4-DoF alignment, but is by SE(3).
  const auto tilted = from_tum_trajectory(test::transformed(test::helix(120), kT));
  EvalOptions o;
  o.align = AlignMode::kPosYaw;
  EXPECT_GT(evaluate(gt, tilted, o).ate_trans_m.rmse, 0.1);
  o.align = AlignMode::kSE3;
  EXPECT_LT(evaluate(gt, tilted, o).ate_trans_m.rmse, 1e-9);
}

TEST(EvalAlignment, DegenerateInputsAreErrors) {
  std::vector<Vec3> line, line2;
  for (int i = 0; i < 10; ++i) {
    line.push_back(Vec3(i, 0, 0));
    line2.push_back(Vec3(0, i, 0));
  }
  // Collinear points have one non-zero singular value: rotation about the line is unobservable.
  EXPECT_THROW(umeyama(line, line2, false), Error);
  EXPECT_THROW(umeyama(line, std::vector<Vec3>(3), false), Error);
  EXPECT_THROW(parse_align_mode("se2"), Error);
}

TEST(EvalInvariance, RigidTransformGivesZeroAteAndUnchangedRte) {
  // A noisy estimate, then the same estimate in another world frame.
  Trajectory noisy = test::helix(300);
  for (size_t i = 0; i < noisy.size(); ++i) {
    const double k = static_cast<double>(i);
    noisy[i].T_w_b = noisy[i].T_w_b * SE3::exp((Vec6() << 0.01 * std::sin(k), 0.02 * std::cos(0.7 * k),
                                                0.005 * std::sin(1.3 * k), 0.004 * std::sin(0.3 * k),
                                                0.003 * std::cos(k), 0.002 * std::sin(2 * k))
                                                   .finished());
  }
  const auto gt = from_tum_trajectory(test::helix(300));
  const auto est = from_tum_trajectory(noisy);
  const auto est_moved = from_tum_trajectory(test::transformed(noisy, kT));
  const auto gt_moved = from_tum_trajectory(test::transformed(test::helix(300), kT));

  // The ground truth itself, moved rigidly: zero ATE after alignment.
  const EvalResult zero = evaluate(gt, gt_moved);
  EXPECT_LT(zero.ate_trans_m.rmse, 1e-9);
  EXPECT_LT(zero.ate_rot_deg.rmse, 1e-6);
  EXPECT_LT(zero.rte_trans_m.rmse, 1e-9);

  const EvalResult a = evaluate(gt, est);
  const EvalResult b = evaluate(gt, est_moved);
  EXPECT_GT(a.ate_trans_m.rmse, 1e-3);
  EXPECT_NEAR(a.ate_trans_m.rmse, b.ate_trans_m.rmse, 1e-9);
  EXPECT_NEAR(a.rte_trans_m.rmse, b.rte_trans_m.rmse, 1e-9);
  EXPECT_NEAR(a.rte_rot_deg.rmse, b.rte_rot_deg.rmse, 1e-7);
  EXPECT_EQ(a.n_rte_pairs, b.n_rte_pairs);
  // RTE needs no alignment at all: without it the moved estimate gives the same RTE.
  EvalOptions none;
  none.align = AlignMode::kNone;
  const EvalResult c = evaluate(gt, est_moved, none);
  EXPECT_NEAR(a.rte_trans_m.rmse, c.rte_trans_m.rmse, 1e-9);
  EXPECT_GT(c.ate_trans_m.rmse, 1.0);  // but ATE is large without alignment
}

}  // namespace vti::eval
