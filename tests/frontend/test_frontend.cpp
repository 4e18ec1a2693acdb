// Direct tracking recovers a known motion; stereo epipolar search recovers known depth.
#include <gtest/gtest.h>

#include "core/frontend/coarse_tracker.hpp"
#include "core/frontend/epipolar_search.hpp"
#include "core/frontend/keyframe_policy.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "plane_scene.hpp"

namespace vti::frontend {
namespace {

struct Pair {
  CameraModel K = vti::test::test_camera();
  vti::test::PlaneScene scene;
  SE3 T_w_ref;
  cv::Mat depth;
  photometric::ImagePyramid ref;
  std::vector<DepthPoint> points;
  Pair() {
    ref = photometric::ImagePyramid::build(scene.render(K, T_w_ref, &depth));
    photometric::PixelSelectorOptions o;
    o.target_points = 1200;
    for (const auto& s : photometric::select_pixels(ref, o))
      points.push_back({double(s.x), double(s.y), 1.0 / depth.at<float>(s.y, s.x)});
  }
};

TEST(CoarseTracker, RecoversKnownMotionFromIdentity) {
  Pair p;
  ASSERT_GT(p.points.size(), 500u);
  const SE3 T_ref_new(so3::exp(Vec3(0.01, -0.015, 0.02)), Vec3(0.12, -0.05, 0.15));
  const auto img = photometric::ImagePyramid::build(p.scene.render(p.K, p.T_w_ref * T_ref_new));
  // Brightness change between the frames: the affine model must absorb it.
  cv::Mat brighter = img.image(0) * 1.1 + 5.0;
  const auto frame = photometric::ImagePyramid::build(brighter);
  TrackingReference ref(p.ref, p.K, p.points, 5);
  CoarseTracker tracker;
  const auto r = tracker.track(ref, frame, SE3(), 0, 0);
  ASSERT_TRUE(r.success) << "rmse " << r.rmse;
  const SE3 err = r.T_new_ref * T_ref_new;  // identity when exact
  EXPECT_LT(err.translation().norm(), 0.005);
  EXPECT_LT(so3::angle(err.rotation()) * 180 / M_PI, 0.05);
  EXPECT_NEAR(std::exp(r.alpha), 1.1, 0.01);
  EXPECT_NEAR(r.b, 5.0, 1.5);
  EXPECT_LT(r.rmse, 3.0);
  EXPECT_GT(r.flow_t, 1.0);
}

// Two cameras of one rig aligned in one solve (the cross-spectral host and TIR partner): the host's
// motion comes out right even when the host image carries no texture at all, because the
// partner, offset by its extrinsic, sees the motion; each stream keeps its own affine brightness.
TEST(CoarseTracker, PartnerStreamAlignsTheSameBodyMotion) {
  Pair host;
  const SE3 T_c0_c1(so3::exp(Vec3(0.01, 0.02, -0.01)), Vec3(0.3, 0.02, 0.0));  // partner pose in the host camera
  const SE3 T_ref_new(so3::exp(Vec3(0.01, -0.015, 0.02)), Vec3(0.12, -0.05, 0.15));  // host camera motion
  cv::Mat pdepth;
  const auto partner_ref = photometric::ImagePyramid::build(host.scene.render(host.K, host.T_w_ref * T_c0_c1, &pdepth));
  std::vector<DepthPoint> ppoints;
  photometric::PixelSelectorOptions so;
  so.target_points = 1200;
  for (const auto& s : photometric::select_pixels(partner_ref, so))
    ppoints.push_back({double(s.x), double(s.y), 1.0 / pdepth.at<float>(s.y, s.x)});
  const SE3 T_w_new = host.T_w_ref * T_ref_new;
  const auto partner_new = photometric::ImagePyramid::build(host.scene.render(host.K, T_w_new * T_c0_c1) * 0.8 + 20.0);
  const TrackingReference href(host.ref, host.K, host.points, 5), pref(partner_ref, host.K, ppoints, 5);
  const PartnerStream ps{&pref, &partner_new, T_c0_c1.inverse()};
  CoarseTracker tracker;
  // Host frame textured: both streams agree.
  const auto host_new = photometric::ImagePyramid::build(host.scene.render(host.K, T_w_new));
  auto r = tracker.track(href, host_new, ps, SE3(), {0, 0, 0, 0});
  ASSERT_TRUE(r.success) << "rmse " << r.rmse;
  EXPECT_EQ(r.streams, 2);
  SE3 err = r.T_new_ref * T_ref_new;
  EXPECT_LT(err.translation().norm(), 0.005);
  EXPECT_LT(so3::angle(err.rotation()) * 180 / M_PI, 0.05);
  EXPECT_NEAR(std::exp(r.alpha1), 0.8, 0.01);
  EXPECT_NEAR(r.b1, 20.0, 2.0);
  EXPECT_NEAR(r.alpha, 0.0, 0.01);
  // Host frame blank (a dark, saturated or textureless RGB image): the partner alone carries it.
  const cv::Mat blank(host.K.height, host.K.width, CV_32F, cv::Scalar(128));
  r = tracker.track(href, photometric::ImagePyramid::build(blank), ps, SE3(), {0, 0, 0, 0});
  err = r.T_new_ref * T_ref_new;
  EXPECT_LT(err.translation().norm(), 0.01);
  EXPECT_LT(so3::angle(err.rotation()) * 180 / M_PI, 0.1);
  const auto host_only = tracker.track(href, photometric::ImagePyramid::build(blank), SE3(), 0, 0);
  EXPECT_GT((host_only.T_new_ref * T_ref_new).translation().norm(), 0.05) << "the host stream alone cannot see the motion";
}

TEST(CoarseTracker, ReportsFailureOnUnrelatedImage) {
  Pair p;
  TrackingReference ref(p.ref, p.K, p.points, 5);
  const auto other = photometric::ImagePyramid::build(vti::test::render_texture(320, 256, 11));
  CoarseTracker tracker;
  const auto r = tracker.track(ref, other, SE3(), 0, 0);
  // Either declared failed, or a large residual that the caller can reject: never a silent "fine".
  EXPECT_TRUE(!r.success || r.rmse > 10.0) << r.rmse;
}

TEST(EpipolarSearch, StereoDepthMatchesTruth) {
  Pair p;
  const SE3 T_c0_c1(so3::exp(Vec3(0.002, -0.003, 0.001)), Vec3(0.3, 0.0, 0.0));  // right camera, 0.3 m baseline
  const auto right = photometric::ImagePyramid::build(p.scene.render(p.K, p.T_w_ref * T_c0_c1));
  EpipolarSearchOptions o;
  int ok = 0, good = 0;
  for (size_t i = 0; i < p.points.size(); i += 5) {
    const auto& pt = p.points[i];
    const auto patch = photometric::make_host_patch(p.ref.level(0), Vec2(pt.u, pt.v), 50.0);
    const auto r = epipolar_search(patch, p.K, p.K, right.level(0), T_c0_c1.inverse(), o.min_rho, o.max_rho, 1.0, 0.0, o);
    if (!r.ok) continue;
    ++ok;
    if (std::abs(r.rho - pt.rho) / pt.rho < 0.02) ++good;
  }
  const int tried = static_cast<int>((p.points.size() + 4) / 5);
  EXPECT_GT(ok, tried / 2);
  EXPECT_GT(good, static_cast<int>(0.9 * ok));
}

TEST(EpipolarSearch, PrunedScanGivesTheSameResultAsTheFullScan) {
  Pair p;
  const SE3 T_c0_c1(so3::exp(Vec3(0.002, -0.003, 0.001)), Vec3(0.3, 0.0, 0.0));
  // Different texture in the target too: ambiguous and failing searches must agree as well.
  const auto right = photometric::ImagePyramid::build(p.scene.render(p.K, p.T_w_ref * T_c0_c1));
  const auto unrelated = photometric::ImagePyramid::build(vti::test::render_texture(320, 256, 11));
  EpipolarSearchOptions pruned, full;
  full.prune_scan = false;
  int compared = 0, accepted = 0;
  for (const auto* target : {&right, &unrelated})
    for (size_t i = 0; i < p.points.size(); i += 3) {
      const auto& pt = p.points[i];
      const auto patch = photometric::make_host_patch(p.ref.level(0), Vec2(pt.u, pt.v), 50.0);
      const auto a = epipolar_search(patch, p.K, p.K, target->level(0), T_c0_c1.inverse(), 0.005, 2.0, 1.0, 0.0, pruned);
      const auto b = epipolar_search(patch, p.K, p.K, target->level(0), T_c0_c1.inverse(), 0.005, 2.0, 1.0, 0.0, full);
      ASSERT_EQ(a.ok, b.ok) << i;
      ASSERT_EQ(static_cast<int>(a.fail), static_cast<int>(b.fail)) << i;
      ASSERT_EQ(a.rho, b.rho) << i;
      ASSERT_EQ(a.quality, b.quality) << i;
      ASSERT_EQ(a.energy, b.energy) << i;
      ++compared;
      accepted += a.ok;
    }
  EXPECT_GT(compared, 500);
  EXPECT_GT(accepted, 100);              // the comparison covers real matches
  EXPECT_LT(accepted, compared * 3 / 4);  // and rejected searches
}

TEST(KeyframePolicy, FlowAndBrightnessTriggerKeyframes) {
  KeyframePolicyOptions o;
  TrackingResult r;
  r.rmse = 5;
  r.flow_t = 1;
  r.flow_full = 1;
  EXPECT_FALSE(needs_keyframe(r, 640, 480, 5, 0.1, o));
  r.flow_t = 30 * 30;  // 30 px translational flow: 0.04 * 30 > 1
  EXPECT_TRUE(needs_keyframe(r, 640, 480, 5, 0.1, o));
  r.flow_t = 1;
  r.alpha = 0.6;       // brightness change: 2 * 0.6 > 1
  EXPECT_TRUE(needs_keyframe(r, 640, 480, 5, 0.1, o));
  r.alpha = 0;
  r.rmse = 11;         // RMSE doubled
  EXPECT_TRUE(needs_keyframe(r, 640, 480, 5, 0.1, o));
  r.rmse = 5;
  EXPECT_TRUE(needs_keyframe(r, 640, 480, 5, o.max_interval_s + 0.01, o));
}

}  // namespace
}  // namespace vti::frontend
