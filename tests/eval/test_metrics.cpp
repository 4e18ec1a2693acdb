#include <cmath>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/evaluate.hpp"
#include "eval/metrics.hpp"
#include "tests/support/test_support.hpp"

namespace vti::eval {

TEST(EvalPairs, ByFramesConsecutiveAndAllPairs) {
  EXPECT_EQ(pairs_by_frames(7, 3, false), (IdPairs{{0, 3}, {3, 6}}));
  EXPECT_EQ(pairs_by_frames(5, 3, true), (IdPairs{{0, 3}, {1, 4}}));
  EXPECT_EQ(pairs_by_frames(5, 1, false).size(), 4u);
  EXPECT_THROW(pairs_by_frames(5, 0, false), Error);
}

TEST(EvalPairs, ByPathStartsWhereThePathFirstReachesDelta) {
  // Steps of 0.4 m: the path reaches 1 m at index 3 (1.2 m), then again 3 steps later.
  std::vector<Vec3> p;
  for (int i = 0; i < 10; ++i) p.push_back(Vec3(0.4 * i, 0, 0));
  EXPECT_EQ(pairs_by_path(p, 1.0, 0.1, false), (IdPairs{{3, 6}, {6, 9}}));
  // All pairs: for each i the j whose path is nearest 1 m (1.2 m here: 0.2 off), within tol.
  EXPECT_TRUE(pairs_by_path(p, 1.0, 0.1, true).empty());
  const IdPairs all = pairs_by_path(p, 1.2, 0.1, true);
  ASSERT_EQ(all.size(), 7u);
  EXPECT_EQ(all.front(), (std::pair<size_t, size_t>{0, 3}));
  EXPECT_EQ(all.back(), (std::pair<size_t, size_t>{6, 9}));
}

TEST(EvalMetrics, RotationAngleIsGeodesicAndExactForTinyAngles) {
  EXPECT_NEAR(rotation_angle_rad(so3::exp(Vec3(0, 0, 0.5))), 0.5, 1e-15);
  EXPECT_NEAR(rotation_angle_rad(so3::exp(Vec3(1e-9, 0, 0))), 1e-9, 1e-22);
  EXPECT_NEAR(rotation_angle_rad(so3::exp(Vec3(0, M_PI - 1e-6, 0))), M_PI - 1e-6, 1e-9);
}

// A straight 20 m drive along x, 12.5 cm per frame (exact in binary, so path sums are exact), 10 Hz.
static TrajectoryData straight(const std::function<SE3(double x)>& pose_at) {
  TrajectoryData d;
  d.format = "memory";
  for (int i = 0; i <= 160; ++i) {
    const double x = 0.125 * i;
    const SE3 T = pose_at(x);
    d.t_ns.push_back(1'000'000'000LL + 100'000'000LL * i);
    d.t_s.push_back(1.0 + 0.1 * i);
    d.poses.push_back({T.rotation(), T.translation()});
  }
  return d;
}

TEST(EvalAnalytic, ConstantHeadingDriftGivesRtePerMetre) {
  // The estimate drifts sideways by c metres per metre travelled: every 1 m pair is off by c.
  const double c = 0.02;
  const auto gt = straight([](double x) { return SE3(Quat::Identity(), Vec3(x, 0, 0)); });
  const auto est = straight([&](double x) { return SE3(Quat::Identity(), Vec3(x, c * x, 0)); });
  EvalOptions o;
  o.align = AlignMode::kNone;  // a straight line leaves the rotation about it unobservable
  const EvalResult r = evaluate(gt, est, o);
  // Estimate steps are 0.125 * sqrt(1 + c^2) > 0.125 m, so every 8th pose closes 1 m: pairs
  // (8, 16), ..., (152, 160), each spanning 1 m of ground truth.
  EXPECT_EQ(r.n_rte_pairs, 19u);
  EXPECT_NEAR(r.rte_trans_m.rmse, c * 1.0, 1e-9);
  EXPECT_NEAR(r.rte_trans_m.std, 0.0, 1e-9);
  EXPECT_NEAR(r.rte_rot_deg.rmse, 0.0, 1e-9);
  // ATE grows linearly: |c x| over x = 0..20 -> rmse = c * sqrt(mean(x^2)).
  double s = 0;
  for (int i = 0; i <= 160; ++i) s += (0.125 * i) * (0.125 * i);
  EXPECT_NEAR(r.ate_trans_m.rmse, c * std::sqrt(s / 161.0), 1e-9);
}

TEST(EvalAnalytic, ConstantYawDriftGivesRotationRtePerMetre) {
  const double k_deg_per_m = 0.5;
  const double k = k_deg_per_m * M_PI / 180.0;
  const auto gt = straight([](double x) { return SE3(Quat::Identity(), Vec3(x, 0, 0)); });
  const auto est = straight([&](double x) { return SE3(so3::exp_quat(Vec3(0, 0, k * x)), Vec3(x, 0, 0)); });
  EvalOptions o;
  o.align = AlignMode::kNone;
  const EvalResult r = evaluate(gt, est, o);
  EXPECT_NEAR(r.rte_rot_deg.rmse, k_deg_per_m, 1e-9);
  EXPECT_NEAR(r.rte_rot_deg.max, k_deg_per_m, 1e-9);
  EXPECT_EQ(r.n_rte_pairs, 19u);
  // By frames: 4-frame pairs span 0.5 m, half the angle.
  o.delta_unit = DeltaUnit::kFrames;
  o.delta = 4;
  const EvalResult f = evaluate(gt, est, o);
  EXPECT_EQ(f.n_rte_pairs, 40u);
  EXPECT_NEAR(f.rte_rot_deg.mean, 0.5 * k_deg_per_m, 1e-9);
}

TEST(EvalOptionsTest, FractionalFrameDeltaIsAnError) {
  EvalOptions o;
  o.delta_unit = DeltaUnit::kFrames;
  o.delta = 2.5;
  EXPECT_THROW(o.validate(), Error);
  o.delta = 2;
  EXPECT_NO_THROW(o.validate());
}

TEST(EvalOptionsTest, EnumsRoundTripThroughTheConfigAndRejectUnknownWords) {
  EvalOptions o;
  config::apply_json(o, {{"align", "posyaw"}, {"delta_unit", "f"}, {"delta", 3}}, "eval.json");
  EXPECT_EQ(o.align, AlignMode::kPosYaw);
  EXPECT_EQ(o.delta_unit, DeltaUnit::kFrames);
  const auto j = config::to_json(o);
  EXPECT_EQ(j["align"], "posyaw");
  EXPECT_EQ(j["delta_unit"], "f");
  EvalOptions bad;
  EXPECT_THROW(config::apply_json(bad, {{"align", "bogus"}}, "eval.json"), Error);
  EXPECT_THROW(config::apply_json(bad, {{"delta_unit", "km"}}, "eval.json"), Error);
}

}  // namespace vti::eval
