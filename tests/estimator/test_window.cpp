// The sliding window on its own: keyframe insertion and which keyframe marginalisation removes,
// the marginalisation prior's consistency with the full problem, point activation, and the
// outlier rejection of photometric residuals.
#include <gtest/gtest.h>

#include "core/estimator/window.hpp"
#include "tests/estimator/stage_fixtures.hpp"
#include "tests/imu/synthetic_motion.hpp"

namespace vti::estimator {
namespace {

/// Keyframes along a smooth synthetic motion with exact IMU between them; the estimates start
/// off the truth, so the window has to solve for them. No points: IMU factors and priors only.
struct ImuWindow {
  explicit ImuWindow(int max_keyframes, bool marginalize = true) {
    o.sensors.cameras = {"cam0", "cam1"};
    o.window.max_keyframes = max_keyframes;
    o.window.marginalize = marginalize;
    o.window.max_iterations = 30;
    o.window.function_tolerance = 1e-14;
    o.window.max_solver_time_s = 1e6;  // as in blocking mode: no wall-clock cut, deterministic
    rig = make_rig(test::test_calibration(), o.sensors, o.intensity);
    for (const auto& s : motion.samples(0.0, 3.0, 200.0)) imu.add(s);
    window = std::make_unique<SlidingWindow>(rig, o, &Logger::silent());
  }
  void add(int id) {
    const double t = 0.4 * id;
    auto kf = std::make_unique<Keyframe>();
    kf->id = id;
    kf->t_ns = static_cast<Timestamp>(t * 1e9);
    kf->frame = test::frame_at(kf->t_ns, 2, 0);
    // Estimates off the truth by a few centimetres and centimetres per second.
    const Vec3 dp(0.03 * std::sin(id + 1.0), -0.02 * id, 0.01);
    kf->pose = backend::se3_to_block(SE3(motion.rotation(t), motion.position(t) + dp));
    kf->speed_bias.setZero();
    kf->speed_bias.head<3>() = motion.velocity(t) + Vec3(0.02, -0.01, 0.03 * id);
    if (!window->empty()) {
      const Keyframe& prev = window->newest();
      kf->preint = std::make_shared<imu::Preintegration>(imu::preintegrate(
          imu.slice(prev.t_ns, kf->t_ns), prev.t_ns, kf->t_ns, prev.gyro_bias(), prev.accel_bias(), rig.noise));
    }
    window->add_keyframe(std::move(kf));
  }
  void solve(int times) {
    for (int i = 0; i < times; ++i) window->optimize();
  }
  EstimatorOptions o;
  Rig rig;
  vti::test::SyntheticMotion motion;
  ImuBuffer imu;
  std::unique_ptr<SlidingWindow> window;
};

TEST(SlidingWindow, MarginalisesTheOldestKeyframeOnceTheWindowIsFull) {
  ImuWindow w(3);
  for (int id = 0; id < 3; ++id) w.add(id);
  w.solve(1);
  EXPECT_TRUE(w.window->marginalize().empty()) << "a window at its size keeps every keyframe";
  w.add(3);
  w.solve(1);
  const SE3 oldest = w.window->at(0).T_w_b();
  const auto gone = w.window->marginalize();
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].t_ns, 0);  // keyframe 0
  EXPECT_LT((gone[0].T_w_b.translation() - oldest.translation()).norm(), 1e-12);
  ASSERT_EQ(w.window->size(), 3u);
  EXPECT_EQ(w.window->at(0).id, 1);
  EXPECT_EQ(w.window->newest().id, 3);
  // The new oldest keyframe has no predecessor in the window, so no IMU factor of its own.
  EXPECT_EQ(w.window->at(0).preint, nullptr);
  EXPECT_NE(w.window->at(1).preint, nullptr);
}

// The first keyframe's state prior is centred on the state the keyframe had when it joined, not
// on the latest estimate: the gauge the IMU factors cannot see (position, yaw) comes back after
// every keyframe is moved in it, instead of staying wherever the last solve left it.
TEST(SlidingWindow, FirstStatePriorHoldsTheStartStateAcrossSolves) {
  ImuWindow w(4);
  for (int id = 0; id < 3; ++id) w.add(id);
  const Vec3 start = w.window->at(0).T_w_b().translation();
  w.solve(3);
  const Vec3 solved = w.window->at(0).T_w_b().translation();
  const Vec3 shift(0.2, -0.1, 0.05);
  for (size_t i = 0; i < w.window->size(); ++i) {
    Keyframe& kf = w.window->at(i);
    kf.pose = backend::se3_to_block(SE3(kf.T_w_b().rotation(), kf.T_w_b().translation() + shift));
  }
  w.solve(3);
  EXPECT_LT((w.window->at(0).T_w_b().translation() - solved).norm(), 1e-3) << "back where the prior holds it";
  EXPECT_LT((solved - start).norm(), 1e-3) << "the prior's position sigma is 1 mm";
}

/// Marks keyframe index i as a host of metric priors (a point whose prior flag is set).
void give_prior(ImuWindow& w, size_t i) {
  MapPoint p;
  p.rho = 0.2;
  p.rho_prior = 0.2;
  p.prior_sigma = 0.01;
  p.metric_prior = true;
  w.window->at(i).points.push_back(p);
}

/// Solves a full window of 4, marginalises one keyframe (the oldest, or with `middle` the second
/// one, as scale-aware marginalisation does when the oldest hosts priors), shifts every kept
/// keyframe by the same offset (a direction the IMU factors alone cannot see) and solves again:
/// the kept states return to the full problem's minimum only if the prior carries what the
/// dropped keyframe held. Returns the largest position error against that minimum.
double error_after_marginalising(bool marginalize, bool middle = false) {
  ImuWindow w(3, marginalize);
  for (int id = 0; id < 4; ++id) w.add(id);
  w.solve(6);
  std::vector<SE3> minimum;
  for (size_t i = 0; i < 4; ++i)
    if (i != (middle ? 1u : 0u)) minimum.push_back(w.window->at(i).T_w_b());
  if (middle) give_prior(w, 0);
  EXPECT_EQ(w.window->marginalize().size(), 1u);
  EXPECT_EQ(w.window->at(0).id, middle ? 0 : 1);
  const Vec3 shift(0.2, -0.1, 0.05);
  // The middle case keeps keyframe 0 with its first-state prior, which holds it wherever it is:
  // only the keyframes after the marginalised one move.
  for (size_t i = middle ? 1 : 0; i < 3; ++i) {
    Keyframe& kf = w.window->at(i);
    kf.pose = backend::se3_to_block(SE3(kf.T_w_b().rotation(), kf.T_w_b().translation() + shift));
  }
  w.solve(6);
  double worst = 0;
  for (size_t i = 0; i < 3; ++i)
    worst = std::max(worst, (w.window->at(i).T_w_b().translation() - minimum[i].translation()).norm());
  return worst;
}

TEST(SlidingWindow, MarginalisationPriorKeepsTheFullProblemsMinimum) {
  EXPECT_LT(error_after_marginalising(true), 2e-3);
  EXPECT_LT(error_after_marginalising(true, true), 2e-3) << "a middle keyframe's prior links its neighbours";
  EXPECT_GT(error_after_marginalising(false, true), 0.1);
  // The same window that drops the oldest keyframe instead keeps the shift: the check above
  // would catch a prior that lost the dropped keyframe's information.
  EXPECT_GT(error_after_marginalising(false), 0.1);
}

// Scale-aware marginalisation: while the window holds fewer prior points than
// window.min_prior_landmarks, the oldest keyframes hosting priors stay (at most
// max_extra_keyframes of them) and the oldest other keyframe goes; its IMU factor to its
// successor is then in the prior.
TEST(SlidingWindow, ScaleAwareMarginalisationKeepsPriorHosts) {
  ImuWindow w(3);
  w.o.window.max_extra_keyframes = 2;
  for (int id = 0; id < 4; ++id) w.add(id);
  give_prior(w, 0);
  auto gone = w.window->marginalize();
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].t_ns, 400'000'000) << "keyframe 1 left, not keyframe 0";
  EXPECT_EQ(w.window->at(0).id, 0);
  EXPECT_EQ(w.window->at(1).id, 2);
  EXPECT_EQ(w.window->at(1).preint, nullptr) << "the IMU factor 1-2 is in the prior";
  EXPECT_EQ(w.window->kept_for_priors(), 1);
  // Two prior hosts at the front: both kept, the next one goes.
  give_prior(w, 1);
  w.add(4);
  gone = w.window->marginalize();
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(w.window->at(0).id, 0);
  EXPECT_EQ(w.window->at(1).id, 2);
  EXPECT_EQ(w.window->at(2).id, 4);
  // More prior hosts than max_extra_keyframes: the oldest goes after all.
  w.o.window.max_extra_keyframes = 1;
  w.add(5);
  gone = w.window->marginalize();
  EXPECT_EQ(w.window->at(0).id, 0) << "one prior host kept";
  EXPECT_EQ(w.window->at(1).id, 4) << "the second prior host (2) went once the extra budget was used";
  // Enough prior points in the window: plain oldest-first.
  w.o.window.min_prior_landmarks = 1;
  w.add(6);
  gone = w.window->marginalize();
  EXPECT_EQ(w.window->at(0).id, 4);
  w.solve(2);
  for (size_t i = 0; i < w.window->size(); ++i) EXPECT_TRUE(w.window->at(i).T_w_b().all_finite());
}

TEST(SlidingWindow, ActivatedPointsJoinTheirHostUpToItsCap) {
  ImuWindow w(7);
  w.add(0);
  w.add(1);
  std::vector<MapPoint> pts(5);
  for (auto& p : pts) p.rho = 0.2;
  EXPECT_EQ(w.window->add_points(0, pts, 3), 3);
  EXPECT_EQ(w.window->at(0).points.size(), 3u);
  // Dropped points do not count against the cap.
  w.window->at(0).points[0].dropped = true;
  EXPECT_EQ(w.window->add_points(0, pts, 3), 1);
  EXPECT_EQ(w.window->add_points(1, pts, 2), 2);
  EXPECT_EQ(w.window->add_points(42, pts, 10), 0) << "a host that left the window takes nothing";
}

TEST(SlidingWindow, OccludedPointsAreRejectedAsOutliersAndDropped) {
  EstimatorOptions o;
  o.sensors.cameras = {"cam0"};
  o.window.max_solver_time_s = 1e6;  // as in blocking mode: no wall-clock cut, deterministic
  const Rig rig = make_rig(test::test_calibration(), o.sensors, o.intensity);
  SlidingWindow window(rig, o, &Logger::silent());
  window.set_imu_enabled(false);  // visual only: the first pose holds the gauge
  const CameraModel K = vti::test::test_camera();
  const vti::test::PlaneScene plane;
  const SE3 T_w_c1(Mat3::Identity(), Vec3(0.3, 0.02, 0.0));
  cv::Mat depth0;
  const cv::Mat img0 = plane.render(K, SE3(), &depth0);
  cv::Mat img1 = plane.render(K, T_w_c1);
  const cv::Rect occluder(200, 40, 90, 150);
  img1(occluder).setTo(0.0f);  // something in front of the plane in the second view only
  auto make_kf = [&](int id, const SE3& T_w_b, const cv::Mat& img) {
    auto kf = std::make_unique<Keyframe>();
    kf->id = id;
    kf->t_ns = id * 100'000'000;
    auto frame = test::frame_at(kf->t_ns, 1, 1, img);
    kf->frame = frame;
    kf->pose = backend::se3_to_block(T_w_b);
    kf->speed_bias.setZero();
    return kf;
  };
  auto kf0 = make_kf(0, SE3(), img0);
  enum class Seen { kOccluded, kClear, kEdge };
  std::vector<Seen> seen;
  const auto& L0 = kf0->frame->cams[0].pyramid.level(0);
  for (int y = 12; y < K.height - 12; y += 12)
    for (int x = 12; x < K.width - 12; x += 12) {
      MapPoint p;
      p.patch = photometric::make_host_patch(L0, Vec2(x, y), o.photometric.gradient_c);
      const double z = depth0.at<float>(y, x);
      p.rho = 1.0 / z;
      const Vec3 X = T_w_c1.inverse() * Vec3((x - K.cx) / K.fx * z, (y - K.cy) / K.fy * z, z);
      const cv::Point uv(static_cast<int>(K.fx * X.x() / X.z() + K.cx), static_cast<int>(K.fy * X.y() / X.z() + K.cy));
      // A pattern reaches 2-3 px from its centre: points within 6 px of the occluder's edge see
      // part of both and are left out of the count.
      const cv::Rect inner(occluder.x + 6, occluder.y + 6, occluder.width - 12, occluder.height - 12);
      const cv::Rect outer(occluder.x - 6, occluder.y - 6, occluder.width + 12, occluder.height + 12);
      seen.push_back(inner.contains(uv) ? Seen::kOccluded : outer.contains(uv) ? Seen::kEdge : Seen::kClear);
      kf0->points.push_back(std::move(p));
    }
  window.add_keyframe(std::move(kf0));
  window.add_keyframe(make_kf(1, T_w_c1, img1));
  const WindowSolveStats st = window.optimize();
  EXPECT_GT(st.outliers_removed, 0);
  int occ = 0, occ_dropped = 0, clear = 0, clear_kept = 0;
  const auto& pts = window.at(0).points;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (seen[i] == Seen::kOccluded) {
      ++occ;
      occ_dropped += pts[i].dropped && pts[i].is_outlier_for(1);
    } else if (seen[i] == Seen::kClear) {
      ++clear;
      clear_kept += !pts[i].dropped;
    }
  }
  ASSERT_GT(occ, 20);
  EXPECT_GE(occ_dropped, 0.9 * occ) << occ_dropped << " of " << occ << " occluded points rejected";
  EXPECT_GE(clear_kept, 0.9 * clear) << clear_kept << " of " << clear << " visible points kept";
}

}  // namespace
}  // namespace vti::estimator
