// The Initializer performs every transition of the start, with its reason: the stereo start
// (accepted, rejected and retried, pending in real time), the monocular two-view bootstrap up to
// the IMU initialisation, refinement and running, and each failure (IF) with its message.
#include <gtest/gtest.h>

#include "core/estimator/initializer.hpp"
#include "tests/estimator/stage_fixtures.hpp"

namespace vti::estimator {
namespace {

using init::InitState;
using test::ScriptedBackend;
constexpr Timestamp kFrame = 40'000'000;  // 25 Hz

struct Start {
  explicit Start(std::vector<std::string> cams, Mode mode = Mode::kBlocking, bool use_imu = true) {
    o.sensors.cameras = std::move(cams);
    o.sensors.use_imu = use_imu;
    rig = make_rig(test::test_calibration(), o.sensors, o.intensity);
    init = std::make_unique<Initializer>(StageContext{rig, o, mode, imu, &Logger::silent(), nullptr}, &status);
  }
  ReferencePtr step(Timestamp t, size_t valid = 2, const cv::Mat& host = {}) {
    return init->step(test::frame_at(t, rig.cams.size(), valid, host), 0, backend);
  }
  /// The reasons of the transitions into `to`, in order.
  std::vector<std::string> reasons(InitState to) const {
    std::vector<std::string> out;
    for (const auto& h : init->machine().history())
      if (h.to == to) out.push_back(h.reason);
    return out;
  }
  EstimatorOptions o;
  Rig rig;
  ImuBuffer imu;
  EstimatorStatus status;
  ScriptedBackend backend;
  std::unique_ptr<Initializer> init;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(Initializer, StereoWaitsForGravityThenStartsAndRuns) {
  Start s({"cam0", "cam1"});
  // No IMU samples yet: no gravity, no start.
  EXPECT_EQ(s.step(0), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kWaitingForImu);
  EXPECT_TRUE(s.backend.jobs.empty());
  test::add_static_imu(&s.imu, -kFrame * 25, kFrame * 100);
  // A frame without its stereo partner's image cannot start either.
  EXPECT_EQ(s.step(kFrame, 1), nullptr);
  EXPECT_TRUE(s.backend.jobs.empty());
  const ReferencePtr ref = s.step(2 * kFrame);
  ASSERT_NE(ref, nullptr);
  ASSERT_EQ(s.backend.jobs.size(), 1u);
  EXPECT_TRUE(s.backend.jobs[0].bootstrap);
  EXPECT_EQ(s.init->state(), InitState::kVisualInertialRefinement);
  EXPECT_TRUE(s.init->initialised());
  ASSERT_EQ(s.reasons(InitState::kStereoBootstrap).size(), 1u);
  EXPECT_TRUE(contains(s.reasons(InitState::kStereoBootstrap)[0], "gravity from")) << s.reasons(InitState::kStereoBootstrap)[0];
  EXPECT_TRUE(contains(s.reasons(InitState::kVisualInertialRefinement)[0], "metric stereo depth"));
  // Refinement lasts init.refinement_keyframes keyframes.
  for (int k = 1; k < s.o.init.refinement_keyframes; ++k) {
    EXPECT_EQ(s.init->state(), InitState::kVisualInertialRefinement) << k;
    s.backend.publish(k, (2 + k) * kFrame, 0);
    ASSERT_NE(s.step((2 + k) * kFrame + 1), nullptr);
  }
  EXPECT_EQ(s.init->state(), InitState::kRunning);
  EXPECT_TRUE(contains(s.reasons(InitState::kRunning)[0], "keyframes of visual-inertial refinement"));
  EXPECT_FALSE(s.status.init_failed);
}

TEST(Initializer, RejectedStereoStartIsRetried) {
  Start s({"cam0", "cam1"});
  test::add_static_imu(&s.imu, -kFrame * 25, kFrame * 100);
  s.backend.verdict = ScriptedBackend::Verdict::kReject;
  EXPECT_EQ(s.step(0), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kWaitingForImu);
  ASSERT_EQ(s.reasons(InitState::kWaitingForImu).size(), 1u);
  EXPECT_EQ(s.reasons(InitState::kWaitingForImu)[0], "too few stereo matches; retrying");
  s.backend.verdict = ScriptedBackend::Verdict::kAccept;
  ASSERT_NE(s.step(kFrame), nullptr);
  EXPECT_EQ(s.backend.jobs.size(), 2u);
  EXPECT_EQ(s.reasons(InitState::kStereoBootstrap).size(), 2u);
  EXPECT_TRUE(s.init->initialised());
}

TEST(Initializer, MovingStartCarriesAttitudeVelocityAndGyroBiasFromRest) {
  Start s({"cam0", "cam1"});
  // Level and at rest until t = 0.5 s (gyro bias bg), then yawing at w(t) = W sin(Om tau) and
  // accelerating at a(t) = A sin(Om tau) along the world x axis (tau: time since the rest): the
  // body's specific force is R_b_w (a, 0, g). Truth: v_x = A/Om (1 - cos Om tau), yaw = W/Om (1 - cos Om tau).
  const Vec3 bg(0.004, -0.003, 0.002);
  const double W = 0.5, A = 3.0, Om = 2 * M_PI, t_move = 0.5;
  auto yaw_at = [&](double tau) { return W / Om * (1 - std::cos(Om * tau)); };
  for (Timestamp t = -kFrame * 25; t <= kFrame * 100; t += 5'000'000) {
    const double tau = std::max(0.0, ns_to_sec(t) - t_move);
    ImuSample m;
    m.t_ns = t;
    m.gyro = bg + Vec3(0, 0, W * std::sin(Om * tau));
    m.accel = Eigen::AngleAxisd(-yaw_at(tau), Vec3::UnitZ()) * Vec3(A * std::sin(Om * tau), 0, 9.81);
    s.imu.add(m);
  }
  s.backend.verdict = ScriptedBackend::Verdict::kReject;
  Timestamp t = 0;
  for (; ns_to_sec(t) < 1.3; t += kFrame) s.step(t);
  s.backend.verdict = ScriptedBackend::Verdict::kAccept;
  ASSERT_NE(s.step(t), nullptr);
  const KeyframeJob& job = s.backend.jobs.back();
  const double tau = ns_to_sec(t) - t_move;
  EXPECT_NEAR(job.v_w.x(), A / Om * (1 - std::cos(Om * tau)), 0.02) << "velocity integrated from rest";
  EXPECT_NEAR(job.v_w.y(), 0.0, 0.02);
  EXPECT_NEAR(job.v_w.z(), 0.0, 0.02);
  EXPECT_LT((job.bg - bg).norm(), 1e-6) << "gyro bias from the rest";
  const Eigen::AngleAxisd dR(job.T_w_b.rotation() * Eigen::AngleAxisd(-yaw_at(tau), Vec3::UnitZ()).toRotationMatrix());
  EXPECT_LT(dR.angle(), 1e-3) << "yaw carried by the bias-corrected gyro";
  EXPECT_TRUE(contains(s.reasons(InitState::kStereoBootstrap).back(), "carried")) << s.reasons(InitState::kStereoBootstrap).back();
  // Without the carry, the moving start takes the accelerometer's tilted gravity and no velocity.
  Start off({"cam0", "cam1"});
  off.o.init.static_attitude_carry_s = 0;
  off.init = std::make_unique<Initializer>(StageContext{off.rig, off.o, Mode::kBlocking, s.imu, &Logger::silent(), nullptr}, &off.status);
  off.backend.verdict = ScriptedBackend::Verdict::kReject;
  for (Timestamp u = 0; u < t; u += kFrame) off.step(u);
  off.backend.verdict = ScriptedBackend::Verdict::kAccept;
  ASSERT_NE(off.step(t), nullptr);
  EXPECT_EQ(off.backend.jobs.back().v_w, Vec3::Zero());
}

TEST(Initializer, RealtimeStereoStartWaitsForTheWindowThread) {
  Start s({"cam0", "cam1"}, Mode::kRealtime);
  test::add_static_imu(&s.imu, -kFrame * 25, kFrame * 100);
  s.backend.verdict = ScriptedBackend::Verdict::kLater;
  EXPECT_EQ(s.step(0), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kStereoBootstrap);
  // Pending: later frames submit nothing more.
  EXPECT_EQ(s.step(kFrame), nullptr);
  EXPECT_EQ(s.backend.jobs.size(), 1u);
  // Rejected: the next frame goes back to waiting and starts again with itself.
  s.backend.decide(false);
  EXPECT_EQ(s.step(2 * kFrame), nullptr);
  EXPECT_EQ(s.backend.jobs.size(), 2u);
  EXPECT_EQ(s.reasons(InitState::kWaitingForImu).size(), 1u);
  EXPECT_EQ(s.init->state(), InitState::kStereoBootstrap);
  // Accepted: the reference arrives and the next frame is tracked against it.
  s.backend.decide(true);
  EXPECT_NE(s.step(3 * kFrame), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kVisualInertialRefinement);
}

TEST(Initializer, NoStartWithinTheLimitFails) {
  Start s({"cam0", "cam1"});
  // Gravity never comes (no IMU samples): IF once init.max_wait_s has passed.
  const Timestamp late = static_cast<Timestamp>((s.o.init.max_wait_s + 0.1) * 1e9);
  EXPECT_EQ(s.step(late - static_cast<Timestamp>(0.2e9)), nullptr);
  EXPECT_FALSE(s.init->failed());
  EXPECT_EQ(s.step(late), nullptr);
  EXPECT_TRUE(s.init->failed());
  EXPECT_TRUE(s.status.init_failed);
  EXPECT_TRUE(contains(s.status.message, "no usable start within")) << s.status.message;
  EXPECT_EQ(s.reasons(InitState::kFailed).at(0), "not initialised within init.max_wait_s");
  EXPECT_TRUE(contains(s.init->unfinished_reason(s.backend), "state failed"));
}

TEST(Initializer, MonocularWithoutImuFailsAtOnce) {
  Start s({"cam0"}, Mode::kBlocking, false);
  EXPECT_EQ(s.step(0, 1), nullptr);
  EXPECT_TRUE(s.init->failed());
  EXPECT_TRUE(contains(s.status.message, "monocular configuration without IMU")) << s.status.message;
}

TEST(Initializer, MonocularTimeoutNamesTheBootstrapsLastProblem) {
  Start s({"cam0"});
  const cv::Mat img = vti::test::PlaneScene().render(vti::test::test_camera(), SE3());
  EXPECT_EQ(s.step(0, 1, img), nullptr);  // no IMU: no gravity for the first view
  EXPECT_EQ(s.init->state(), InitState::kWaitingForImu);
  EXPECT_EQ(s.step(static_cast<Timestamp>(11e9), 1, img), nullptr);
  EXPECT_TRUE(s.init->failed());
  EXPECT_TRUE(contains(s.status.message, "visual bootstrap: no gravity estimate")) << s.status.message;
}

/// Mono over the textured plane, moving sideways and forward without rotating, IMU at rest
/// (its gyro gives the views' rotation: none).
struct MonoStart : Start {
  MonoStart() : Start({"cam0"}) { test::add_static_imu(&imu, -kFrame * 25, kFrame * 400); }
  ReferencePtr frame(int k) {
    const Vec3 v(0.05, 0.01, 0.12);
    return step(k * kFrame, 1, plane.render(vti::test::test_camera(), SE3(Mat3::Identity(), v * k)));
  }
  vti::test::PlaneScene plane;
};

TEST(Initializer, MonocularBootstrapThenImuInitialisationThenRunning) {
  MonoStart s;
  EXPECT_EQ(s.frame(0), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kVisualBootstrap);
  int k = 1;
  for (; k < 40 && s.init->state() == InitState::kVisualBootstrap; ++k) EXPECT_EQ(s.frame(k), nullptr);
  ASSERT_EQ(s.init->state(), InitState::kImuInitialisation) << "two-view bootstrap never ready";
  // Two keyframes, the first hosting the traced points under their soft scale priors.
  ASSERT_EQ(s.backend.jobs.size(), 2u);
  ASSERT_TRUE(s.backend.jobs[0].has_points);
  EXPECT_GE(static_cast<int>(s.backend.jobs[0].points.size()), s.o.init.mono_min_points);
  EXPECT_GT(s.backend.jobs[0].points[0].prior_sigma, 0.0);
  EXPECT_TRUE(contains(s.reasons(InitState::kImuInitialisation)[0], "two-view bootstrap over"));
  // The window is visual until the backend's IMU initialisation: tracked, but not initialised.
  s.backend.publish(1, (k - 1) * kFrame, 0);
  EXPECT_NE(s.frame(k++), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kImuInitialisation);
  EXPECT_FALSE(s.init->initialised());
  s.backend.message = "scale 1.02";
  s.backend.publish(2, (k - 1) * kFrame, 1);
  EXPECT_NE(s.frame(k++), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kVisualInertialRefinement);
  EXPECT_EQ(s.reasons(InitState::kVisualInertialRefinement).at(0), "IMU initialised: scale 1.02");
  s.backend.publish(2 + s.o.init.refinement_keyframes, (k - 1) * kFrame, 1);
  EXPECT_NE(s.frame(k++), nullptr);
  EXPECT_EQ(s.init->state(), InitState::kRunning);
}

TEST(Initializer, MonocularImuInitialisationThatNeverSucceedsFails) {
  MonoStart s;
  int k = 0;
  for (; k < 40 && s.init->state() != InitState::kImuInitialisation; ++k) s.frame(k);
  ASSERT_EQ(s.init->state(), InitState::kImuInitialisation);
  s.backend.message = "accelerometer excitation too low";
  s.backend.publish(1, k * kFrame, 0);
  const Timestamp late = static_cast<Timestamp>((s.o.init.max_wait_s + 0.1) * 1e9);
  EXPECT_EQ(s.init->step(test::frame_at(late, 1, 1, s.plane.render(vti::test::test_camera(), SE3())), 0, s.backend),
            nullptr);
  EXPECT_TRUE(s.init->failed());
  EXPECT_EQ(s.reasons(InitState::kFailed).at(0), "IMU initialisation did not succeed within init.max_wait_s");
  EXPECT_TRUE(contains(s.status.message, "(last: accelerometer excitation too low)")) << s.status.message;
}

}  // namespace
}  // namespace vti::estimator
