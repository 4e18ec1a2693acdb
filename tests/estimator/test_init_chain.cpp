// The monocular IMU initialisation's keyframes (init_chain_inputs): the last unbroken run of the
// chain within the span, with marginalised keyframes' poses found by stamp.
#include <gtest/gtest.h>

#include "core/estimator/init_chain.hpp"

namespace vti::estimator {
namespace {

constexpr Timestamp kStep = 200'000'000;  // keyframes every 0.2 s

std::vector<ImuSample> static_imu(Timestamp t1) {
  std::vector<ImuSample> s;
  for (Timestamp t = -kStep; t <= t1 + kStep; t += 5'000'000) {
    ImuSample m;
    m.t_ns = t;
    m.accel = Vec3(0, 0, 9.81);
    s.push_back(m);
  }
  return s;
}

struct Chain {
  explicit Chain(int n) {
    const auto imu = static_imu(n * kStep);
    for (int i = 0; i < n; ++i) {
      InitLink l;
      l.t_ns = i * kStep;
      if (i > 0)
        l.preint = std::make_shared<imu::Preintegration>(
            imu::preintegrate(imu, (i - 1) * kStep, i * kStep, Vec3::Zero(), Vec3::Zero(), imu::ImuNoise()));
      links.push_back(l);
      poses.push_back({l.t_ns, SE3(Mat3::Identity(), Vec3(0.1 * i, 0, 0))});
    }
  }
  std::vector<InitLink> links;
  std::vector<StampedPose> poses;
};

TEST(InitChain, TakesTheKeyframesWithinTheSpan) {
  const Chain c(8);  // 0 .. 1.4 s
  std::vector<imu::VisualKeyframe> vk;
  std::vector<imu::Preintegration> pre;
  ASSERT_TRUE(init_chain_inputs(c.links, c.poses, SE3(), 5 * kStep, 3, &vk, &pre));
  ASSERT_EQ(vk.size(), 6u) << "0.4 .. 1.4 s";
  EXPECT_EQ(pre.size(), 5u);
  EXPECT_EQ(vk.front().t_ns, 2 * kStep);
  EXPECT_NEAR(vk.front().T_v_c.translation().x(), 0.2, 1e-12) << "the pose found by its stamp";
  EXPECT_EQ(pre.front().t_start(), 2 * kStep);
  EXPECT_FALSE(init_chain_inputs(c.links, c.poses, SE3(), 5 * kStep, 7, &vk, &pre)) << "fewer than min_keyframes";
}

TEST(InitChain, StopsAtABreakAndNeedsEveryPose) {
  Chain c(8);
  // Keyframe 4's preintegration does not start at keyframe 3: the run is 4 .. 7.
  c.links[4].preint = std::make_shared<imu::Preintegration>(
      imu::preintegrate(static_imu(8 * kStep), 2 * kStep, 4 * kStep, Vec3::Zero(), Vec3::Zero(), imu::ImuNoise()));
  std::vector<imu::VisualKeyframe> vk;
  std::vector<imu::Preintegration> pre;
  ASSERT_TRUE(init_chain_inputs(c.links, c.poses, SE3(), 100 * kStep, 3, &vk, &pre));
  EXPECT_EQ(vk.size(), 4u);
  EXPECT_EQ(vk.front().t_ns, 4 * kStep);
  c.poses.erase(c.poses.begin() + 5);
  EXPECT_FALSE(init_chain_inputs(c.links, c.poses, SE3(), 100 * kStep, 3, &vk, &pre)) << "a keyframe without a pose";
}

TEST(InitChain, TheWindowKeepsItsOwnKeyframesStates) {
  imu::ImuInitResult r;
  for (int i = 0; i < 5; ++i) {
    r.T_w_b.push_back(SE3(Mat3::Identity(), Vec3(i, 0, 0)));
    r.velocities_w.push_back(Vec3(0, i, 0));
  }
  const std::vector<Timestamp> chain{0, 10, 20, 30, 40};
  imu::ImuInitResult kept = r;
  ASSERT_TRUE(keep_window_states(chain, {20, 30, 40}, &kept));
  ASSERT_EQ(kept.T_w_b.size(), 3u);
  ASSERT_EQ(kept.velocities_w.size(), 3u);
  EXPECT_EQ(kept.T_w_b[0].translation().x(), 2.0);
  EXPECT_EQ(kept.velocities_w[2].y(), 4.0);
  imu::ImuInitResult missing = r;
  EXPECT_FALSE(keep_window_states(chain, {20, 35}, &missing)) << "a window keyframe outside the chain";
  EXPECT_EQ(missing.T_w_b.size(), 5u) << "unchanged";
}

}  // namespace
}  // namespace vti::estimator
