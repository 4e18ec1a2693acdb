#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "eval/run_eval.hpp"
#include "tests/eval/eval_test_util.hpp"
#include "tests/support/test_support.hpp"

namespace fs = std::filesystem;

namespace vti::eval {

static void write_status(const std::string& dir, const std::string& status, bool lost = false) {
  nlohmann::json j = {{"status", status},       {"initialised", status != "IF"}, {"init_time_s", 0.4},
                      {"tracking_lost", lost},  {"lost_time_s", lost ? nlohmann::json(12.5) : nlohmann::json()},
                      {"frames_processed", 99}, {"sequence", "DAY-OUT"},        {"config", "cross"},
                      {"message", ""}};
  config::write_json_file(dir + "/status.json", j);
}

TEST(EvalRun, OkRunWritesEvalJsonWithMetricsAndStatus) {
  const std::string dir = vti::test::temp_dir("eval_run_ok");
  const std::string gt = test::write_temp_tum(dir, "gt.tum", test::helix(100));
  test::write_temp_tum(dir, "trajectory.tum", test::transformed(test::helix(100), SE3(Quat::Identity(), Vec3(1, 0, 0))));
  write_status(dir, "ok");
  const RunEvaluation r = evaluate_run(dir, gt);
  EXPECT_TRUE(r.evaluated);
  const auto j = config::read_json_file(dir + "/eval.json");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["evaluated"].get<bool>());
  for (const char* k : {"ate_trans_rmse_m", "ate_rot_rmse_deg", "rte_trans_rmse_m", "rte_rot_rmse_deg",
                        "n_matched_poses", "n_rte_pairs", "delta", "delta_unit", "align"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_LT(j["ate_trans_rmse_m"].get<double>(), 1e-6);
  EXPECT_EQ(j["n_matched_poses"].get<int>(), 100);
  EXPECT_EQ(j["run_status"]["frames_processed"].get<int>(), 99);
  EXPECT_EQ(j["options"]["align"], "se3");
}

TEST(EvalRun, FailedRunsKeepTheirStatusAndCarryNoNumbers) {
  for (const std::string status : {"TF", "IF", "timeout"}) {
    const std::string dir = vti::test::temp_dir("eval_run_" + status);
    const std::string gt = test::write_temp_tum(dir, "gt.tum", test::helix(100));
    test::write_temp_tum(dir, "trajectory.tum", test::helix(100));  // even a good trajectory is not scored
    write_status(dir, status, status == "TF");
    const RunEvaluation r = evaluate_run(dir, gt);
    EXPECT_FALSE(r.evaluated);
    const auto j = config::read_json_file(dir + "/eval.json");
    EXPECT_EQ(j["status"], status);
    EXPECT_FALSE(j.contains("ate_trans_rmse_m"));
    if (status == "TF") {
      EXPECT_EQ(j["run_status"]["lost_time_s"].get<double>(), 12.5);
    }
  }
}

TEST(EvalRun, MissingStatusIsCrashedAndMalformedStatusIsAnError) {
  const std::string dir = vti::test::temp_dir("eval_run_crash");
  const std::string gt = test::write_temp_tum(dir, "gt.tum", test::helix(100));
  EXPECT_EQ(evaluate_run(dir, gt).status.status, vti::RunStatus::kCrashed);
  std::ofstream(dir + "/status.json") << R"({"status": "fine"})";
  try {
    evaluate_run(dir, gt);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "status");
  }
  std::ofstream(dir + "/status.json") << R"({"status": "ok", "initialised": "yes"})";
  EXPECT_THROW(evaluate_run(dir, gt), Error);
}

TEST(EvalRun, OkRunWithUnusableTrajectoryRecordsTheError) {
  const std::string dir = vti::test::temp_dir("eval_run_short");
  const Trajectory gt_t = test::helix(200);
  const std::string gt = test::write_temp_tum(dir, "gt.tum", gt_t);
  test::write_temp_tum(dir, "trajectory.tum", Trajectory(gt_t.begin(), gt_t.begin() + 50));
  write_status(dir, "ok");
  const RunEvaluation r = evaluate_run(dir, gt);
  EXPECT_FALSE(r.evaluated);
  EXPECT_NE(r.error.find("cover"), std::string::npos) << r.error;
  const auto j = config::read_json_file(dir + "/eval.json");
  EXPECT_TRUE(j["error"].is_string());
}

}  // namespace vti::eval
