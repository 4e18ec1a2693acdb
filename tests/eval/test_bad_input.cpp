#include <fstream>

#include "core/common/error.hpp"
#include "core/io/asl.hpp"
#include "eval/evaluate.hpp"
#include "tests/eval/eval_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace vti::eval {

static std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// Runs `f`, expects a vti::Error, returns it for inspection.
template <class F>
static Error expect_error(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected vti::Error";
  return Error("none");
}

TEST(EvalBadInput, MalformedUnsortedAndDuplicateRowsNameTheLine) {
  const std::string dir = vti::test::temp_dir("eval_bad_rows");
  const std::string gt = test::write_temp_tum(dir, "gt.tum", test::helix(50));
  const std::string good = "# header\n1.0 0 0 0 0 0 0 1\n";
  const std::string malformed = write_text(dir + "/m.tum", good + "1.1 0 0 zero 0 0 0 1\n");
  const std::string short_row = write_text(dir + "/s.tum", good + "1.1 0 0 0 0 0 1\n");
  const std::string unsorted = write_text(dir + "/u.tum", good + "1.2 0 0 0 0 0 0 1\n1.1 0 0 0 0 0 0 1\n");
  const std::string duplicate = write_text(dir + "/d.tum", good + "1.0 0 0 0 0 0 0 1\n");
  EXPECT_EQ(expect_error([&] { evaluate_files(gt, malformed); }).context().line, 3);
  EXPECT_EQ(expect_error([&] { evaluate_files(gt, short_row); }).context().line, 3);
  const Error u = expect_error([&] { evaluate_files(gt, unsorted); });
  EXPECT_EQ(u.context().line, 4);
  EXPECT_NE(std::string(u.what()).find("earlier"), std::string::npos);
  // Duplicates in the estimate are errors by default...
  const Error d = expect_error([&] { evaluate_files(gt, duplicate); });
  EXPECT_EQ(d.context().line, 3);
  EXPECT_NE(std::string(d.what()).find("duplicate"), std::string::npos);
  // ...and unsorted ground truth stays an error even where duplicates are tolerated.
  const Error g = expect_error([&] { evaluate_files(unsorted, gt); });
  EXPECT_EQ(g.context().line, 4);
  EXPECT_EQ(g.context().file, unsorted);
}

TEST(EvalBadInput, TooFewMatchesStatesCountsAndBothRanges) {
  const std::string dir = vti::test::temp_dir("eval_bad_units");
  const Trajectory gt = test::helix(100);  // stamps around 1000 s
  Trajectory ms = gt;                      // the same run written in milliseconds
  for (auto& p : ms) p.t_ns *= 1000;
  const std::string gt_path = test::write_temp_tum(dir, "gt.tum", gt);
  const std::string ms_path = test::write_temp_tum(dir, "ms.tum", ms);
  const Error e = expect_error([&] { evaluate_files(gt_path, ms_path); });
  const std::string m = e.what();
  EXPECT_NE(m.find("too few matched poses (0 < 10)"), std::string::npos) << m;
  EXPECT_NE(m.find("[1000.000000, 1009.900000]"), std::string::npos) << m;        // gt range
  EXPECT_NE(m.find("[1000000.000000, 1009900.000000]"), std::string::npos) << m;  // est range
  EXPECT_NE(m.find("100 poses"), std::string::npos) << m;
  // Fewer than 10 poses, even perfectly matched.
  const Trajectory few(gt.begin(), gt.begin() + 9);
  EXPECT_NE(std::string(expect_error([&] { evaluate(from_tum_trajectory(few), from_tum_trajectory(few)); }).what())
                .find("9 < 10"),
            std::string::npos);
}

TEST(EvalBadInput, LowCoverageIsAnError) {
  const Trajectory gt = test::helix(200);
  const Trajectory part(gt.begin(), gt.begin() + 80);  // 40% of the span
  const Error e = expect_error([&] { evaluate(from_tum_trajectory(gt), from_tum_trajectory(part)); });
  EXPECT_NE(std::string(e.what()).find("cover 39.7%"), std::string::npos) << e.what();
  EvalOptions o;
  o.min_coverage = 0.3;
  EXPECT_NO_THROW(evaluate(from_tum_trajectory(gt), from_tum_trajectory(part), o));
  const Trajectory most(gt.begin(), gt.begin() + 120);
  EXPECT_NO_THROW(evaluate(from_tum_trajectory(gt), from_tum_trajectory(most)));
}

TEST(EvalBadInput, NanosecondStampsInATumFileAreRejected) {
  const std::string dir = vti::test::temp_dir("eval_bad_ns");
  const std::string gt = test::write_temp_tum(dir, "gt.tum", test::helix(50));
  const std::string ns = write_text(dir + "/ns.tum", "1403636579763555584 0 0 0 0 0 0 1\n");
  const Error e = expect_error([&] { evaluate_files(gt, ns); });
  EXPECT_EQ(e.context().line, 1);
}

TEST(EvalBadInput, AslGroundTruthIsDetectedAndEvaluated) {
  const std::string dir = vti::test::temp_dir("eval_asl");
  const Trajectory traj = test::helix(120);
  std::vector<GroundTruthState> states;
  for (const auto& p : traj) {
    GroundTruthState s;
    s.t_ns = p.t_ns;
    s.T_w_b = p.T_w_b;
    states.push_back(s);
  }
  const std::string csv = dir + "/data.csv";
  io::write_asl_groundtruth(csv, states);
  EXPECT_EQ(detect_trajectory_format(csv), "asl");
  const std::string est = test::write_temp_tum(dir, "est.tum", test::transformed(traj, SE3(Quat::Identity(), Vec3(1, 2, 3))));
  EXPECT_EQ(detect_trajectory_format(est), "tum");
  const EvalResult r = evaluate_files(csv, est);
  EXPECT_EQ(r.gt_format, "asl");
  EXPECT_EQ(r.n_matched_poses, 120u);
  EXPECT_LT(r.ate_trans_m.rmse, 1e-6);
  // An ASL row with a missing column names its line.
  write_text(dir + "/bad.csv", "#timestamp,p_x,p_y,p_z,q_w,q_x,q_y,q_z\n1000000000,0,0,0,1,0,0,0\n1100000000,0,0,0,1,0\n");
  EXPECT_EQ(expect_error([&] { evaluate_files(dir + "/bad.csv", est); }).context().line, 3);
}

}  // namespace vti::eval
