// End to end on a generated smoke-profile DAY-OUT: runs blocking twice (bit-identical output)
// and checks the SE(3)-aligned ATE against the exact ground truth.
#include <set>

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/config/config.hpp"
#include "eval/oracle/oracle.hpp"
#include "core/estimator/run_sequence.hpp"
#include "core/io/image_io.hpp"
#include "core/common/source_dir.hpp"
#include "core/io/dataset.hpp"
#include "core/io/tum.hpp"
#include "sequences/generate.hpp"
#include "tests/support/test_support.hpp"

namespace vti::estimator {
namespace {

using vti::test::slurp;

// SE(3) Umeyama alignment (no scale) on associated positions; returns the translation RMSE.
double ate_rmse(const Trajectory& est, const std::vector<GroundTruthState>& gt, int* matched) {
  std::vector<Vec3> a, b;
  size_t j = 0;
  for (const auto& p : est) {
    while (j + 1 < gt.size() && std::llabs(gt[j + 1].t_ns - p.t_ns) <= std::llabs(gt[j].t_ns - p.t_ns)) ++j;
    if (std::llabs(gt[j].t_ns - p.t_ns) > 10'000'000) continue;
    a.push_back(p.T_w_b.translation());
    b.push_back(gt[j].T_w_b.translation());
  }
  *matched = static_cast<int>(a.size());
  if (a.size() < 3) return 1e9;
  Eigen::Matrix3Xd A(3, a.size()), B(3, b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    A.col(i) = a[i];
    B.col(i) = b[i];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(A, B, false);
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += ((T.topLeftCorner<3, 3>() * A.col(i) + T.topRightCorner<3, 1>()) - B.col(i)).squaredNorm();
  return std::sqrt(s / a.size());
}

class EndToEnd : public ::testing::Test {
 protected:
  // CTest runs each case as its own process, in parallel: each process gets its own folder.
  static void SetUpTestSuite() {
    root_ = vti::test::process_temp_dir("estimator_e2e");
    auto spec = sequences::sequence_spec("DAY-OUT");
    auto profile = sequences::profile_by_name("smoke", "DAY-OUT");
    profile.max_duration_s = 3.0;  // keeps the test short: ~75 frame sets, ~2 s of motion
    const auto r = sequences::generate(spec, profile, root_, 7, Logger::silent(), true);
    seq_ = r.path;
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(root_); }
  static std::string root_, seq_;
};
std::string EndToEnd::root_, EndToEnd::seq_;

TEST_F(EndToEnd, StereoRgbBlockingIsDeterministicAndAccurate) {
  RunOptions o;
  o.sequence_dir = seq_;
  o.config = "stereo-rgb";
  o.progress = false;
  o.out_dir = root_ + "/run_a";
  const auto a = run_sequence(o);
  o.out_dir = root_ + "/run_b";
  const auto b = run_sequence(o);
  EXPECT_EQ(a.status, RunStatus::kOk) << a.message;
  EXPECT_EQ(slurp(root_ + "/run_a/trajectory.tum"), slurp(root_ + "/run_b/trajectory.tum"));
  EXPECT_EQ(slurp(root_ + "/run_a/keyframes.tum"), slurp(root_ + "/run_b/keyframes.tum"));
  const auto ds = io::Dataset::open(seq_);
  const auto traj = io::read_tum(root_ + "/run_a/trajectory.tum");
  EXPECT_GT(traj.size(), 0.8 * ds.frames("cam0").size());
  int matched = 0;
  const double ate = ate_rmse(traj, ds.groundtruth(), &matched);
  double length = 0;
  for (size_t i = 1; i < ds.groundtruth().size(); ++i)
    length += (ds.groundtruth()[i].T_w_b.translation() - ds.groundtruth()[i - 1].T_w_b.translation()).norm();
  std::printf("stereo-rgb smoke: ATE %.4f m over %d poses, path %.2f m (%.2f%%)\n", ate, matched, length,
              100.0 * ate / std::max(length, 1e-9));
  EXPECT_LT(ate, std::max(0.05 * length, 0.05));
  // The run folder is complete.
  for (const char* f : {"trajectory.tum", "keyframes.tum", "status.json", "stats.json", "config.json", "log.txt",
                        "calibration/camchain-imucam.yaml", "calibration/imu.yaml"})
    EXPECT_TRUE(std::filesystem::exists(root_ + "/run_a/" + f)) << f;
}

// Real-time mode: frames are delivered at the camera rate, tracking runs on the caller's thread
// and keyframes go to the window thread. Tracking must go on while a window job is queued or
// running (it never waits for the backend), the poses must be finite and the run folder complete
// with the real-time figures. Timing-dependent outcomes are not asserted: under load the window
// may lag, so the bound on the ATE is loose and TF (with its reason) is accepted.
TEST_F(EndToEnd, RealtimeModeTracksWhileTheWindowWorks) {
  RunOptions o;
  o.sequence_dir = seq_;
  o.config = "stereo-rgb";
  o.progress = false;
  o.mode = Mode::kRealtime;
  o.out_dir = root_ + "/run_rt";
  const auto s = run_sequence(o);
  ASSERT_TRUE(s.status == RunStatus::kOk || s.status == RunStatus::kTrackingFailure) << to_string(s.status) << " " << s.message;
  const auto status = config::json::parse(slurp(root_ + "/run_rt/status.json"));
  EXPECT_TRUE(status.at("initialised").get<bool>());
  EXPECT_GT(status.at("frames_tracked_while_window_busy").get<int>(), 0);
  const auto stats = config::json::parse(slurp(root_ + "/run_rt/stats.json"));
  EXPECT_EQ(stats.at("mode").get<std::string>(), "realtime");
  EXPECT_GT(stats.at("latency").at("pose_output_period").at("count").get<int>(), 10);
  EXPECT_GT(stats.at("latency").at("pose_latency").at("count").get<int>(), 10);
  const auto ds = io::Dataset::open(seq_);
  const auto traj = io::read_tum(root_ + "/run_rt/trajectory.tum");
  ASSERT_GT(traj.size(), 10u);
  for (const auto& p : traj) ASSERT_TRUE(p.T_w_b.translation().allFinite());
  int matched = 0;
  const double ate = ate_rmse(traj, ds.groundtruth(), &matched);
  std::printf("stereo-rgb smoke real time: %s, ATE %.4f m over %d poses, %d frames tracked while the window worked\n",
              to_string(s.status), ate, matched, status.at("frames_tracked_while_window_busy").get<int>());
  EXPECT_LT(ate, 0.5);
}

// The window's own Schur-complement LM against Ceres' DENSE_SCHUR on the same windows. Solve by
// solve they agree to ~1e-12 except where a step needs the projected line search, whose
// interpolation differs from Ceres' cubic one after the first contraction (final costs within
// ~0.03%); through the window's outlier and keyframe decisions that grows over this run to 1-2 cm
// on the motion-blurred smoke route (measured: 1.2 cm with a first-state prior re-centred at every
// solve, 2.0 cm with its mean kept, 1.3 cm and 2.2 mrad with both solvers run to convergence). The
// bound says the two windows track the same route, not that they agree to solver precision (that
// is tests/backend/test_schur_lm.cpp).
TEST_F(EndToEnd, SchurLmAndCeresWindowsGiveTheSameTrajectory) {
  std::map<std::string, Trajectory> runs;
  for (const std::string solver : {"schur-lm", "ceres"}) {
    const std::string cfg = root_ + "/solver_" + solver + ".json";
    std::ofstream(cfg) << "{\"extends\": \"" << vti::source_dir() << "/configs/stereo-rgb.json\", \"window\": {\"solver\": \""
                       << solver << "\"}}";
    RunOptions o;
    o.sequence_dir = seq_;
    o.config = cfg;
    o.progress = false;
    o.out_dir = root_ + "/run_solver_" + solver;
    const auto r = run_sequence(o);
    ASSERT_EQ(r.status, RunStatus::kOk) << solver << ": " << r.message;
    runs[solver] = io::read_tum(o.out_dir + "/trajectory.tum");
  }
  const auto& a = runs["schur-lm"];
  const auto& b = runs["ceres"];
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 20u);
  double max_dp = 0, max_dr = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t_ns, b[i].t_ns);
    max_dp = std::max(max_dp, (a[i].T_w_b.translation() - b[i].T_w_b.translation()).norm());
    max_dr = std::max(max_dr, Eigen::AngleAxisd(a[i].T_w_b.so3().inverse() * b[i].T_w_b.so3()).angle());
  }
  std::printf("schur-lm vs ceres: max position difference %.2e m, rotation %.2e rad over %zu poses\n", max_dp, max_dr,
              a.size());
  // The solvers agree on one problem to solver precision (tests/backend/test_schur_lm.cpp). Over a
  // whole run their last-digit differences change a keyframe decision or an outlier set here and
  // there, and the trajectories part by that much (see above).
  EXPECT_LT(max_dp, 4e-2);
  EXPECT_LT(max_dr, 4e-3);
}

TEST_F(EndToEnd, StereoTirRunsWithoutCrashAndReportsHonestly) {
  RunOptions o;
  o.sequence_dir = seq_;
  o.config = "stereo-tir";
  o.progress = false;
  o.out_dir = root_ + "/run_tir";
  o.max_frames = 40;
  const auto s = run_sequence(o);
  const auto traj = io::read_tum(root_ + "/run_tir/trajectory.tum", {true, true});
  for (const auto& p : traj) ASSERT_TRUE(p.T_w_b.translation().allFinite());
  // The thermal image's content lags its stamp (the generator's camchain says by how much): the
  // poses are at the content's IMU time, stamp + timeshift_cam_imu.
  const io::Dataset ds = io::Dataset::open(seq_);
  const Timestamp shift = ds.calibration().camera("cam2").time_offset_ns;
  EXPECT_LT(shift, -5'000'000) << "the generator writes the thermal lag as cam2's time offset";
  std::set<Timestamp> stamps;
  for (const auto& r : ds.frames("cam2")) stamps.insert(r.t_ns);
  for (const auto& p : traj) ASSERT_TRUE(stamps.count(p.t_ns - shift)) << p.t_ns;
  int matched = 0;
  const double ate = ate_rmse(traj, io::Dataset::open(seq_).groundtruth(), &matched);
  std::printf("stereo-tir smoke: %s (%s), %d poses, ATE %.4f m\n", to_string(s.status), s.message.c_str(), s.poses, ate);
  // Stereo thermal tracks this daylight sequence: a TF or IF here is a regression. The bound is
  // about twice the ATE it gives (0.04 m over ~1.5 s of motion).
  EXPECT_EQ(s.status, RunStatus::kOk) << s.message;
  EXPECT_GE(s.poses, 35);
  EXPECT_LT(ate, 0.08);
}

// Mono needs a visual bootstrap (parallax) and then enough keyframes with acceleration for the
// IMU initialisation: the 3 s smoke sequence may be too short. Either way the outcome must be
// honest (IF with its reason, no up-to-scale poses written) and blocking mode deterministic;
// poses that are written must be metric (bounded SE(3) ATE, no scale fudge).
TEST_F(EndToEnd, MonoRgbIsHonestAndDeterministic) {
  RunOptions o;
  o.sequence_dir = seq_;
  o.config = "mono-rgb";
  o.progress = false;
  o.out_dir = root_ + "/run_mono_a";
  const auto a = run_sequence(o);
  o.out_dir = root_ + "/run_mono_b";
  const auto b = run_sequence(o);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(slurp(root_ + "/run_mono_a/trajectory.tum"), slurp(root_ + "/run_mono_b/trajectory.tum"));
  // A track that starts and is lost (TF) or a crash is a regression; so is an IF before the
  // visual bootstrap has finished (the message names the state the start stopped in).
  ASSERT_TRUE(a.status == RunStatus::kOk || a.status == RunStatus::kInitFailure) << to_string(a.status) << " " << a.message;
  const auto traj = io::read_tum(root_ + "/run_mono_a/trajectory.tum", {true, true});
  const std::string log = slurp(root_ + "/run_mono_a/log.txt");
  // The bootstrap ran (the state machine entered the mono path, not the stereo one).
  EXPECT_NE(log.find("visual_bootstrap"), std::string::npos);
  EXPECT_EQ(log.find("stereo_bootstrap"), std::string::npos);
  std::printf("mono-rgb smoke: %s (%s), %zu poses\n", to_string(a.status), a.message.c_str(), traj.size());
  if (a.status == RunStatus::kInitFailure) {
    EXPECT_NE(a.message.find("state imu_initialisation"), std::string::npos) << a.message;
    EXPECT_TRUE(traj.empty()) << "up-to-scale poses were written before the IMU initialisation";
    return;
  }
  const auto ds = io::Dataset::open(seq_);
  int matched = 0;
  const double ate = ate_rmse(traj, ds.groundtruth(), &matched);
  std::printf("mono-rgb smoke: ATE %.4f m over %d poses\n", ate, matched);
  EXPECT_LT(ate, 0.2);
}

// A camera stream that gets stuck (a driver repeating its last frame set while the platform keeps
// moving) is inconsistent input: the images say "still", the IMU says "moving". The estimator
// must declare the track lost soon after, not keep emitting poses.
TEST_F(EndToEnd, StuckCameraStreamIsDeclaredLost) {
  const auto ds = io::Dataset::open(seq_);
  const auto opts = config::load_file<EstimatorOptions>(vti::source_dir() + "/configs/stereo-rgb.json");
  Logger log(LogLevel::kOff);
  log.open_file(root_ + "/stuck.log", LogLevel::kDebug);  // for diagnosis when this fails
  Estimator est(ds.calibration(), opts, Mode::kBlocking, &log, nullptr);
  const auto& f0 = ds.frames("cam0");
  const auto& f1 = ds.frames("cam1");
  ASSERT_EQ(f0.size(), f1.size());
  const auto& imu = ds.imu();
  // Moving at ~0.7 m/s, 2.2 s before the end: longer than the IMU coasting allowance, since a
  // repeated frame is no measurement and the estimator coasts on the IMU until then.
  const size_t stuck = f0.size() * 28 / 100;
  std::vector<cv::Mat> held;
  size_t imu_i = 0;
  int poses_after_stuck = 0;
  for (size_t i = 0; i < f0.size(); ++i) {
    const Timestamp t = f0[i].t_ns;
    while (imu_i < imu.size() && imu[imu_i].t_ns <= t) est.add_imu(imu[imu_i++]);
    if (imu_i < imu.size()) est.add_imu(imu[imu_i]);
    FrameSet fs;
    fs.t_ns = t;
    if (i <= stuck) {
      fs.images = {io::read_image(f0[i].path), io::read_image(f1[i].path)};
      if (i == stuck) held = fs.images;
    } else {
      fs.images = held;  // the same pixels again, with the new stamp
    }
    const auto e = est.add_frame(fs);
    if (i > stuck && e.valid) ++poses_after_stuck;
  }
  est.finish();
  const auto st = est.status();
  ASSERT_TRUE(st.initialised) << st.message;
  const double t_stuck = ns_to_sec(f0[stuck].t_ns - f0[0].t_ns);
  std::printf("stream stuck at %.2f s (%zu of %zu frames): %s, %d poses after\n", t_stuck, stuck, f0.size(),
              st.message.c_str(), poses_after_stuck);
  EXPECT_TRUE(st.tracking_lost) << "the stuck stream was tracked to the end: " << st.message;
  ASSERT_TRUE(st.lost_time_s.has_value());
  // Within the IMU coasting allowance (tracking.max_coast_s = 2 s) plus a keyframe or two, and
  // not before the stream got stuck.
  EXPECT_LT(*st.lost_time_s - t_stuck, opts.tracking.max_coast_s + 0.5);
  EXPECT_GT(*st.lost_time_s, t_stuck);
  // The repeated frames were recognised as such (frame-level check), not tracked as "no motion".
  EXPECT_GT(st.frozen_frames, 0);
}

// The estimator's measurement models at the generator's ground truth (vti oracle): the IMU factor
// is consistent with the true states (chi2 ~ its 15 dof), the calibration the estimator reads is
// the one the renderer used (true depth reprojects into the right camera without a shift, the
// stereo search finds the true depth), and direct alignment at true depth converges at the true
// relative pose. A time offset, an extrinsic or intrinsic mismatch, a wrong distortion model or a
// wrong noise model breaks one of these.
TEST_F(EndToEnd, MeasurementModelsAreConsistentWithTheGroundTruth) {
  for (const char* config : {"stereo-rgb", "stereo-tir"}) {
    const auto opts = config::load_file<EstimatorOptions>(vti::source_dir() + "/configs/" + config + ".json");
    OracleOptions oo;
    oo.depth_stride = 10;
    oo.frame_gap = 3;
    const auto j = run_oracle(seq_, opts, oo, Logger::silent());
    SCOPED_TRACE(config);
    std::printf("%s oracle: %s\n", config, j.dump().c_str());
    ASSERT_GT(j["imu"]["intervals"].get<int>(), 2);
    EXPECT_LT(j["imu"]["chi2_mean"].get<double>(), 30.0);
    EXPECT_LT(j["imu"]["rot_err_deg_mean"].get<double>(), 0.05);
    ASSERT_GT(j["stereo"]["frames"].get<int>(), 2);
    EXPECT_LT(std::abs(j["stereo"]["shift_dx_mean"].get<double>()), 0.3);
    EXPECT_LT(std::abs(j["stereo"]["shift_dy_mean"].get<double>()), 0.3);
    EXPECT_NEAR(j["stereo"]["rho_ratio_median"].get<double>(), 1.0, 0.02);
    ASSERT_GT(j["temporal"]["pairs"].get<int>(), 2);
    // The microbolometer's thermal time constant (the generator's tir_thermal_lag, 10 ms) makes a
    // TIR image lag its stamp, which the estimator does not model yet: at the smoke route's turn
    // rates that is about 0.1 deg of frame-to-frame rotation on top of the RGB model's error.
    const bool thermal = std::string(config) == "stereo-tir";
    EXPECT_LT(j["temporal"]["rot_err_deg_abs_mean"].get<double>(), thermal ? 0.2 : 0.1);
  }
}

// A NUC freezes the thermal stream for a few frames; that is not a stuck camera. The same frames
// repeated in more frame sets than tracking.max_frozen_frames are.
TEST_F(EndToEnd, ShortThermalFreezeIsNotAStuckStream) {
  const auto ds = io::Dataset::open(seq_);
  const auto opts = config::load_file<EstimatorOptions>(vti::source_dir() + "/configs/stereo-tir.json");
  for (const int repeats : {3, 20}) {
    Estimator est(ds.calibration(), opts, Mode::kBlocking, nullptr, nullptr);
    std::map<Timestamp, std::string> right;
    for (const auto& r : ds.frames("cam3")) right[r.t_ns] = r.path;
    const auto& left = ds.frames("cam2");
    const auto& imu = ds.imu();
    const size_t freeze_at = left.size() / 3;
    std::vector<cv::Mat> held;
    size_t imu_i = 0;
    for (size_t i = 0; i < left.size(); ++i) {
      const Timestamp t = left[i].t_ns;
      while (imu_i < imu.size() && imu[imu_i].t_ns <= t) est.add_imu(imu[imu_i++]);
      if (imu_i < imu.size()) est.add_imu(imu[imu_i]);
      auto it = right.find(t);
      if (it == right.end()) continue;
      FrameSet fs;
      fs.t_ns = t;
      if (i > freeze_at && i <= freeze_at + static_cast<size_t>(repeats)) {
        fs.images = held;
      } else {
        fs.images = {io::read_image(left[i].path), io::read_image(it->second)};
        held = fs.images;
      }
      est.add_frame(fs);
    }
    est.finish();
    const auto st = est.status();
    SCOPED_TRACE(repeats);
    const bool stuck = st.message.find("stuck stream") != std::string::npos;
    std::printf("thermal stream repeated %d frames: %s\n", repeats, st.message.c_str());
    if (repeats == 3) EXPECT_FALSE(stuck) << st.message;
    else EXPECT_TRUE(stuck) << st.message;
  }
}

}  // namespace
}  // namespace vti::estimator
