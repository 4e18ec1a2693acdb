// Golden values published by evo (doc/performance.md) for TUM fr2_desk with an ORB-SLAM estimate:
// evo_ape tum fr2_desk_groundtruth.txt fr2_desk_ORB.txt -a (SE(3) Umeyama, max_diff 0.01 s).
#include <fmt/format.h>

#include <cstdio>

#include "core/common/error.hpp"
#include "eval/evaluate.hpp"
#include "tests/support/test_support.hpp"

namespace vti::eval {

static std::string f6(double v) { return fmt::format("{:.6f}", v); }

TEST(EvalGolden, TumFr2DeskMatchesEvoToThePrintedDigit) {
  VTI_REQUIRE_SHARED_DATA(dir, "trajectories/tum_fr2_desk");
  const EvalResult r = evaluate_files(dir + "/fr2_desk_groundtruth.txt", dir + "/fr2_desk_ORB.txt");
  std::printf("%s", r.summary().c_str());
  EXPECT_EQ(r.n_matched_poses, 2174u);
  EXPECT_EQ(r.n_gt_poses, 20957u);
  EXPECT_EQ(r.n_est_poses, 2893u);
  EXPECT_EQ(f6(r.ate_trans_m.rmse), "0.008119");
  EXPECT_EQ(f6(r.ate_trans_m.mean), "0.007492");
  EXPECT_EQ(f6(r.ate_trans_m.median), "0.007415");
  EXPECT_EQ(f6(r.ate_trans_m.max), "0.024300");
  // The ground truth repeats one stamp (line 10863); evo keeps it, we keep it with a warning.
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find(":10863:"), std::string::npos) << r.warnings[0];
  EXPECT_GT(r.n_rte_pairs, 0u);
  EXPECT_EQ(r.alignment.scale, 1.0);
}

TEST(EvalGolden, TumFr2DeskStrictDuplicatePolicyNamesTheLine) {
  VTI_REQUIRE_SHARED_DATA(dir, "trajectories/tum_fr2_desk");
  EvalOptions o;
  o.allow_gt_duplicate_stamps = false;
  try {
    evaluate_files(dir + "/fr2_desk_groundtruth.txt", dir + "/fr2_desk_ORB.txt", o);
    FAIL() << "expected a duplicate-stamp error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().line, 10863);
    EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos);
  }
}

TEST(EvalGolden, TumFr1XyzSanity) {
  // No published evo figure for this pair is at hand, so only sanity: RGBD-SLAM on fr1_xyz is
  // accurate to a few centimetres, and most of its ~800 poses find a ground-truth stamp.
  VTI_REQUIRE_SHARED_DATA(dir, "trajectories/tum_fr1_xyz");
  const EvalResult r = evaluate_files(dir + "/freiburg1_xyz-groundtruth.txt", dir + "/freiburg1_xyz-rgbdslam.txt");
  std::printf("%s", r.summary().c_str());
  EXPECT_GT(r.n_matched_poses, 700u);
  EXPECT_LE(r.n_matched_poses, r.n_est_poses);
  EXPECT_GT(r.ate_trans_m.rmse, 0.002);
  EXPECT_LT(r.ate_trans_m.rmse, 0.05);
  EXPECT_LT(r.ate_rot_deg.rmse, 5.0);
  EXPECT_GT(r.coverage, 0.8);  // the ground truth starts ~3.5 s before the estimate
  // Alignment cannot make things worse than none at all.
  EvalOptions none;
  none.align = AlignMode::kNone;
  const EvalResult n = evaluate_files(dir + "/freiburg1_xyz-groundtruth.txt", dir + "/freiburg1_xyz-rgbdslam.txt", none);
  EXPECT_LE(r.ate_trans_m.rmse, n.ate_trans_m.rmse + 1e-12);
  // Sim(3) minimises over a superset of SE(3).
  EvalOptions sim;
  sim.align = AlignMode::kSim3;
  const EvalResult s = evaluate_files(dir + "/freiburg1_xyz-groundtruth.txt", dir + "/freiburg1_xyz-rgbdslam.txt", sim);
  EXPECT_LE(s.ate_trans_m.rmse, r.ate_trans_m.rmse + 1e-12);
}

}  // namespace vti::eval
