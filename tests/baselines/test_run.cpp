// Run + import (+ eval) end to end with the stand-in binary (standin_vio.py), started through each
// system's default command template; and the timeout, crash, failure, empty, truncated, lost and
// not-available paths.
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "baselines_adapters/common/command_template.hpp"
#include "baselines_adapters/common/run_status.hpp"
#include "baselines_adapters/registry.hpp"
#include "baselines_adapters/run_baseline.hpp"
#include "core/common/error.hpp"
#include "core/io/tum.hpp"
#include "tests/baselines/synthetic_sequence.hpp"
#include "tests/support/test_support.hpp"
#ifdef VTI_HAVE_EVAL
#include "eval/run_eval.hpp"
#include "core/common/source_dir.hpp"
#endif

namespace fs = std::filesystem;
using nlohmann::json;

namespace vti::baselines {
namespace bl = ::vti::baselines;  // gtest fixtures have a member named Setup()
namespace {

// ctest runs every case in its own process, possibly in parallel: folders must not be shared.

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

class BaselineRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = test::process_temp_dir("baselines_run");
    seq_ = new test::SyntheticSequence(test::write_synthetic_sequence(dir + "/SYNTH", 60));
    // The stand-in must be executable for the default templates ("{binary} ..."): copy it.
    standin_ = dir + "/standin_vio.py";
    fs::copy_file(vti::source_dir() + "/tests/baselines/standin_vio.py", standin_,
                  fs::copy_options::overwrite_existing);
    ::chmod(standin_.c_str(), 0755);
  }
  static void TearDownTestSuite() { delete seq_; }
  void SetUp() override {
    ::setenv("VTI_STANDIN_GT", (seq_->root + "/mav0/state_groundtruth_estimate0/data.csv").c_str(), 1);
    ::setenv("VTI_STANDIN_MODE", "ok", 1);
    for (const auto& n : adapter_names()) ::unsetenv(binary_env_var(n).c_str());
    options_.systems.orbslam3.extra = "ORBvoc.txt";  // the stand-in does not read it
  }
  BaselineResult run(const std::string& system, bl::Setup setup, const std::string& mode, const std::string& tag,
                     RunOverrides ov = {}) {
    ::setenv("VTI_STANDIN_SYSTEM", system.c_str(), 1);
    ::setenv("VTI_STANDIN_MODE", mode.c_str(), 1);
    if (ov.binary.empty()) ov.binary = standin_;
    return run_baseline(system, setup, seq_->root, test::process_temp_dir("baselines_run_" + tag), options_, ov);
  }
  static test::SyntheticSequence* seq_;
  static std::string standin_;
  BaselinesOptions options_;
};
test::SyntheticSequence* BaselineRun::seq_ = nullptr;
std::string BaselineRun::standin_;

// Relative motion between every 10th pose equals the ground truth's: the import recovered the
// body frame whatever world the system chose.
void expect_relative_poses_match_gt(const Trajectory& est, const test::SyntheticSequence& seq, double tol_m) {
  const Trajectory gt = io::read_tum(seq.root + "/mav0/lidar_gt/data.tum");
  std::map<int64_t, SE3> g;
  for (const auto& p : gt) g[p.t_ns] = p.T_w_b;
  ASSERT_GT(est.size(), 20u);
  for (size_t i = 0; i + 10 < est.size(); i += 10) {
    ASSERT_TRUE(g.count(est[i].t_ns)) << "estimate stamp is not a camera stamp: " << est[i].t_ns;
    ASSERT_TRUE(g.count(est[i + 10].t_ns));
    const SE3 d_est = est[i].T_w_b.inverse() * est[i + 10].T_w_b;
    const SE3 d_gt = g[est[i].t_ns].inverse() * g[est[i + 10].t_ns];
    EXPECT_LT((d_est.translation() - d_gt.translation()).norm(), tol_m);
    EXPECT_LT(so3::angle(d_est.rotation().transpose() * d_gt.rotation()), 1e-4);
  }
}

TEST_F(BaselineRun, EverySystemRunsImportsAndEvaluatesThroughItsDefaultTemplate) {
  const std::vector<std::pair<std::string, bl::Setup>> jobs = {
      {"okvis2", bl::Setup::kStereoRgb},   {"openvins", bl::Setup::kStereoTir}, {"orbslam3", bl::Setup::kStereoRgb},
      {"orbslam3", bl::Setup::kStereoTir}, {"vins-fusion", bl::Setup::kStereoRgb}, {"dmvio", bl::Setup::kMonoRgb},
      {"rovtio", bl::Setup::kRgbTir}};
  for (const auto& [system, setup] : jobs) {
    SCOPED_TRACE(system + " " + setup_name(setup));
    const auto r = run(system, setup, "ok", "ok_" + system + "_" + setup_name(setup));
    EXPECT_EQ(r.status, vti::RunStatus::kOk) << r.message;
    const json st = read_json(r.run_dir + "/status.json");
    EXPECT_EQ(st["status"], "ok");
    EXPECT_EQ(st["method"], find_adapter(system).method());
    EXPECT_EQ(st["group"], setup_group(setup));
    EXPECT_EQ(st["sequence"], "SYNTH");
    EXPECT_TRUE(st["initialised"].get<bool>());
    EXPECT_FALSE(st["tracking_lost"].get<bool>());
    const size_t frames = (setup == bl::Setup::kStereoRgb || setup == bl::Setup::kMonoRgb) ? seq_->stamps.size()
                                                                                   : seq_->tir_stamps.size();
    EXPECT_EQ(st["frames_processed"].get<int>(), static_cast<int>(frames));
    for (const char* f : {"stats.json", "config.json", "log.txt", "calibration/camchain-imucam.yaml",
                          "calibration/imu.yaml", "trajectory.tum"})
      EXPECT_TRUE(fs::exists(r.run_dir + "/" + f)) << f;
    const Trajectory est = io::read_tum(r.run_dir + "/trajectory.tum");
    EXPECT_EQ(est.size(), frames);
    // Printed precision: VINS-Fusion 5 decimals, OpenVINS 6, the others 9.
    const double tol = system == "vins-fusion" ? 5e-5 : system == "openvins" ? 5e-6 : 1e-6;
    expect_relative_poses_match_gt(est, *seq_, tol);
#ifdef VTI_HAVE_EVAL
    const auto ev = eval::evaluate_run(r.run_dir, seq_->root + "/mav0/lidar_gt/data.tum");
    ASSERT_TRUE(ev.evaluated) << ev.error;
    EXPECT_LT(ev.result->ate_trans_m.rmse, 2 * tol);
    EXPECT_TRUE(fs::exists(r.run_dir + "/eval.json"));
#endif
  }
}

TEST_F(BaselineRun, TimeoutKillsTheProcessGroupAndKeepsThePartialTrajectory) {
  RunOverrides ov;
  ov.timeout_s = 4.0;  // the stand-in writes half, then sleeps 60 s (slack for a loaded machine)
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run("rovtio", bl::Setup::kRgbTir, "hang", "timeout", ov);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, vti::RunStatus::kTimeout) << r.message;
  EXPECT_LT(wall, 50.0);  // killed: the stand-in would otherwise sleep 60 s
  // Whatever the stand-in wrote before it hung is imported (how much depends on machine load).
  const std::string native = r.run_dir + "/work/rovtio_odometry.tum";
  size_t rows = 0;
  if (fs::exists(native)) {
    std::ifstream in(native);
    std::string line;
    while (std::getline(in, line)) rows += !line.empty();
  }
  EXPECT_EQ(r.poses, rows);
  EXPECT_EQ(read_json(r.run_dir + "/status.json")["status"], "timeout");
  const json stats = read_json(r.run_dir + "/stats.json");
  EXPECT_GE(stats["wall_s"].get<double>(), 4.0);
}

TEST_F(BaselineRun, CrashAndFailureAreCrashedWithTheReason) {
  const auto c = run("vins-fusion", bl::Setup::kStereoTir, "crash", "crash");
  EXPECT_EQ(c.status, vti::RunStatus::kCrashed);
  EXPECT_NE(c.message.find("signal 6"), std::string::npos) << c.message;
  EXPECT_GT(c.poses, 0u);
  const auto f = run("okvis2", bl::Setup::kStereoTir, "fail", "fail");
  EXPECT_EQ(f.status, vti::RunStatus::kCrashed);
  EXPECT_NE(f.message.find("exit code 3"), std::string::npos) << f.message;
}

TEST_F(BaselineRun, EmptyOutputIsIfAndTruncatedOrLostOutputIsTf) {
  const auto e = run("dmvio", bl::Setup::kMonoRgb, "empty", "empty");
  EXPECT_EQ(e.status, vti::RunStatus::kInitFailure) << e.message;
  EXPECT_FALSE(read_json(e.run_dir + "/status.json")["initialised"].get<bool>());
  EXPECT_FALSE(fs::exists(e.run_dir + "/trajectory.tum"));

  const auto t = run("vins-fusion", bl::Setup::kStereoRgb, "truncate", "truncate");
  EXPECT_EQ(t.status, vti::RunStatus::kTrackingFailure) << t.message;
  const json st = read_json(t.run_dir + "/status.json");
  EXPECT_TRUE(st["tracking_lost"].get<bool>());
  EXPECT_NEAR(st["lost_time_s"].get<double>(), 0.04 * (seq_->stamps.size() / 2 - 1), 1e-6);
  EXPECT_EQ(t.poses, seq_->stamps.size() / 2);  // the cut last line is dropped

  const auto l = run("orbslam3", bl::Setup::kStereoRgb, "lost", "lost");
  EXPECT_EQ(l.status, vti::RunStatus::kTrackingFailure) << l.message;
  EXPECT_NE(l.message.find("gap"), std::string::npos);
}

TEST_F(BaselineRun, MissingBinaryIsNotAvailable) {
  ::setenv("VTI_STANDIN_SYSTEM", "okvis2", 1);
  const auto r = run_baseline("okvis2", bl::Setup::kStereoRgb, seq_->root, test::process_temp_dir("baselines_run_na"), options_);
  EXPECT_EQ(r.status, vti::RunStatus::kNotAvailable);
  EXPECT_NE(r.message.find("VTI_OKVIS2_BINARY"), std::string::npos) << r.message;
  const json st = read_json(r.run_dir + "/status.json");
  EXPECT_EQ(st["status"], "n/a");
  EXPECT_EQ(st["method"], "OKVIS2");
  EXPECT_FALSE(fs::exists(r.run_dir + "/trajectory.tum"));

  RunOverrides ov;
  ov.binary = "/nonexistent/okvis_app_synchronous";
  EXPECT_EQ(run("okvis2", bl::Setup::kStereoRgb, "ok", "na2", ov).status, vti::RunStatus::kNotAvailable);

  // The environment variable is honoured.
  ::setenv("VTI_ROVTIO_BINARY", standin_.c_str(), 1);
  ::setenv("VTI_STANDIN_SYSTEM", "rovtio", 1);
  const auto e = run_baseline("rovtio", bl::Setup::kRgbTir, seq_->root, test::process_temp_dir("baselines_run_env"), options_);
  EXPECT_EQ(e.status, vti::RunStatus::kOk) << e.message;
}

TEST_F(BaselineRun, BadRequestsAreErrors) {
  EXPECT_THROW(run_baseline("dmvio", bl::Setup::kStereoRgb, seq_->root, test::process_temp_dir("baselines_bad"), options_), Error);
  EXPECT_THROW(run_baseline("kimera", bl::Setup::kStereoRgb, seq_->root, test::process_temp_dir("baselines_bad"), options_), Error);
  EXPECT_THROW(parse_setup("stereo"), Error);
  RunOverrides ov;
  ov.binary = standin_;
  ov.command = "{binary} {nonsense}";
  EXPECT_THROW(run_baseline("rovtio", bl::Setup::kRgbTir, seq_->root, test::process_temp_dir("baselines_bad"), options_, ov), Error);
}

TEST_F(BaselineRun, VtiBaselineCommandWritesTheRunFolder) {
  const std::string vti = test::vti_binary();
  if (!fs::exists(vti)) GTEST_SKIP() << "vti not built: " << vti;
  const std::string out = test::process_temp_dir("baselines_cli") + "/run";
  ::setenv("VTI_STANDIN_SYSTEM", "dmvio", 1);
  const std::string cmd = "'" + vti + "' baseline --name dmvio --setup mono-rgb --sequence '" + seq_->root +
                          "' --out '" + out + "' --binary '" + standin_ + "' --log-level off > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const json st = read_json(out + "/status.json");
  EXPECT_EQ(st["status"], "ok");
  EXPECT_EQ(st["method"], "DM-VIO");
  EXPECT_EQ(st["group"], "Mono RGB");
  EXPECT_EQ(st["config"], "dmvio-mono-rgb");
  // Bad input is one error line and exit status 1.
  const std::string bad = "'" + vti + "' baseline --name dmvio --setup stereo-rgb --sequence '" + seq_->root +
                          "' --out '" + out + "' > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
}

TEST(BaselineCommand, TemplateKeepsPathsWithSpacesAsOneArgument) {
  const auto argv = expand_command("{binary}  files={images} --x", {{"binary", "/a b/run"}, {"images", "/c d/e"}}, "t");
  ASSERT_EQ(argv.size(), 3u);
  EXPECT_EQ(argv[0], "/a b/run");
  EXPECT_EQ(argv[1], "files=/c d/e");
  EXPECT_EQ(argv[2], "--x");
  EXPECT_THROW(expand_command("{binary} {config", {{"binary", "x"}}, "t"), Error);
}

TEST(BaselineStatus, ClassificationAndSnapping) {
  std::vector<int64_t> frames;
  for (int i = 0; i < 100; ++i) frames.push_back(1'000'000'000LL + i * 40'000'000LL);
  StatusOptions opt;
  Trajectory all;
  for (const int64_t t : frames) all.push_back({t + 300, SE3()});  // float round-off of 300 ns
  const Trajectory snapped = finalize_trajectory(all, frames, opt.snap_tolerance_ms);
  ASSERT_EQ(snapped.size(), frames.size());
  EXPECT_EQ(snapped[7].t_ns, frames[7]);
  const auto ok = classify_output(snapped, frames, opt);
  EXPECT_EQ(ok.status, vti::RunStatus::kOk);
  EXPECT_NEAR(*ok.init_time_s, 0.0, 1e-12);
  EXPECT_EQ(ok.frames_processed, 100);

  EXPECT_EQ(classify_output({}, frames, opt).status, vti::RunStatus::kInitFailure);
  EXPECT_EQ(classify_output(Trajectory(snapped.begin(), snapped.begin() + 1), frames, opt).status, vti::RunStatus::kInitFailure);
  const auto early = classify_output(Trajectory(snapped.begin(), snapped.begin() + 60), frames, opt);
  EXPECT_EQ(early.status, vti::RunStatus::kTrackingFailure);
  EXPECT_NEAR(*early.lost_time_s, 59 * 0.04, 1e-9);
  EXPECT_EQ(early.frames_processed, 60);
  Trajectory gap(snapped.begin(), snapped.begin() + 20);
  gap.insert(gap.end(), snapped.begin() + 60, snapped.end());
  EXPECT_EQ(classify_output(gap, frames, opt).status, vti::RunStatus::kTrackingFailure);
  // Late initialisation is not a failure, but it is reported.
  const auto late = classify_output(Trajectory(snapped.begin() + 25, snapped.end()), frames, opt);
  EXPECT_EQ(late.status, vti::RunStatus::kOk);
  EXPECT_NEAR(*late.init_time_s, 1.0, 1e-9);
  // Duplicates: the last one written wins; far stamps are not snapped.
  Trajectory dup = {{frames[1], SE3(Quat::Identity(), Vec3(1, 0, 0))}, {frames[1], SE3(Quat::Identity(), Vec3(2, 0, 0))},
                    {frames[2] + 5'000'000, SE3()}};
  const Trajectory d = finalize_trajectory(dup, frames, opt.snap_tolerance_ms);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].T_w_b.translation().x(), 2.0);
  EXPECT_EQ(d[1].t_ns, frames[2] + 5'000'000);
}

TEST(BaselineOptions, ShippedConfigLoadsAndMatchesTheDefaults) {
  const std::string path = vti::source_dir() + "/configs/baselines.json";
  ASSERT_TRUE(fs::exists(path));
  const BaselinesOptions loaded = load_options(path);
  const BaselinesOptions defaults;
  for (const auto& n : adapter_names()) {
    EXPECT_EQ(loaded.system(n).command, defaults.system(n).command) << n;
    EXPECT_EQ(loaded.system(n).output, defaults.system(n).output) << n;
    // The benchmark sweeps every set-up each adapter supports.
    std::vector<std::string> supported;
    for (const bl::Setup s : find_adapter(n).setups()) supported.push_back(setup_name(s));
    EXPECT_EQ(loaded.system(n).setups, supported) << n;
  }
  // A set-up the system cannot run is a configuration error naming the field.
  const std::string bad = test::process_temp_dir("baselines_bad_config") + "/baselines.json";
  std::ofstream(bad) << R"({"systems": {"dmvio": {"setups": ["stereo-rgb"]}}})";
  try {
    load_options(bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().field, "systems.dmvio.setups");
  }
  EXPECT_EQ(binary_env_var("vins-fusion"), "VTI_VINS_FUSION_BINARY");
}

}  // namespace
}  // namespace vti::baselines
