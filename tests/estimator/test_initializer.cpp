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
