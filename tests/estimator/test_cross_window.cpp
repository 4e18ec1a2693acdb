// The cross-spectral window: points hosted in the TIR camera are observed in the TIR camera of
// the other keyframes only, and not in a keyframe whose TIR image is missing (NUC fallback);
// metric inverse-depth priors fix the scale a visual window cannot see, and a wrong one is
// removed; the matcher's priors reach their keyframe or are dropped and counted; its seeds
// narrow the tracer's immature points.
#include <gtest/gtest.h>

#include "core/estimator/immature_tracer.hpp"
#include "core/estimator/prior_injection.hpp"
#include "core/estimator/window.hpp"
#include "tests/estimator/stage_fixtures.hpp"
#include "tests/frontend/plane_scene.hpp"

namespace vti::estimator {
namespace {

/// A visual-only window (the first pose holds the gauge) over keyframes along x, each rendering
/// the textured plane in the host camera and, for the cross rig, the TIR camera.
struct PlaneWindow {
  explicit PlaneWindow(std::vector<std::string> cams) {
    o.sensors.cameras = std::move(cams);
    o.window.max_solver_time_s = 1e6;
    o.window.max_iterations = 30;
    o.window.function_tolerance = 1e-12;
    rig = make_rig(test::test_calibration(), o.sensors, o.intensity);
    window = std::make_unique<SlidingWindow>(rig, o, &Logger::silent());
    window->set_imu_enabled(false);
  }
  /// Keyframe `id` with its body at T_w_b (its estimate starting at T_w_b_init, if given); camera
  /// c's image is missing when !live[c].
  Keyframe& add(int id, const SE3& T_w_b, std::array<bool, 2> live = {true, true},
                const SE3* T_w_b_init = nullptr) {
    auto kf = std::make_unique<Keyframe>();
    kf->id = id;
    kf->t_ns = id * 100'000'000LL;
    auto frame = std::make_shared<PreparedFrame>();
    frame->t_ns = kf->t_ns;
    frame->cams.resize(rig.cams.size());
    for (size_t c = 0; c < rig.cams.size(); ++c) {
      if (!live[c]) continue;
      cv::Mat depth;
      frame->cams[c].valid = true;
      frame->cams[c].pyramid = photometric::ImagePyramid::build(plane.render(K, T_w_b * rig.cams[c].T_b_c, &depth));
      depths.push_back(depth);
    }
    kf->frame = frame;
    kf->pose = backend::se3_to_block(T_w_b_init ? *T_w_b_init : T_w_b);
    kf->speed_bias.setZero();
    window->add_keyframe(std::move(kf));
    return window->newest();
  }
  /// Grid points of camera c of keyframe kf, at their true inverse depth times `rho_factor`.
  void add_points(Keyframe& kf, size_t c, double rho_factor, int step = 16) {
    cv::Mat depth;
    plane.render(K, kf.T_w_b() * rig.cams[c].T_b_c, &depth);
    const auto& L0 = kf.frame->cams[c].pyramid.level(0);
    for (int y = 16; y < K.height - 16; y += step)
      for (int x = 16; x < K.width - 16; x += step) {
        MapPoint p;
        p.cam = static_cast<int>(c);
        p.patch = photometric::make_host_patch(L0, Vec2(x, y), o.photometric.gradient_c);
        p.rho = rho_factor / depth.at<float>(y, x);
        kf.points.push_back(p);
      }
  }
  EstimatorOptions o;
  Rig rig;
  CameraModel K = vti::test::test_camera();
  vti::test::PlaneScene plane;
  std::vector<cv::Mat> depths;
  std::unique_ptr<SlidingWindow> window;
};

double true_rho(const PlaneWindow& w, const Keyframe& kf, const MapPoint& p) {
  cv::Mat depth;
  w.plane.render(w.K, kf.T_w_b() * w.rig.cams[static_cast<size_t>(p.cam)].T_b_c, &depth);
  return 1.0 / depth.at<float>(static_cast<int>(p.patch.uv.y()), static_cast<int>(p.patch.uv.x()));
}

TEST(CrossWindow, TirPointsAreSeenInTheTirCameraAndNotDuringANuc) {
  PlaneWindow w({"cam0", "cam3"});
  Keyframe& kf0 = w.add(0, SE3());
  w.add_points(kf0, 0, 1.0);
  w.add_points(kf0, 1, 1.15);  // TIR depths 15 % off: the TIR residuals must pull them back
  w.add(1, SE3(Mat3::Identity(), Vec3(0.25, 0.0, 0.0)), {true, false});  // NUC: no TIR image
  WindowSolveStats st = w.window->optimize();
  EXPECT_GT(st.camera_residuals[0], 50);
  EXPECT_EQ(st.camera_residuals[1], 0) << "no TIR factor targets a keyframe without a TIR image";
  w.add(2, SE3(Mat3::Identity(), Vec3(0.5, 0.02, 0.0)));
  st = w.window->optimize();
  EXPECT_GT(st.camera_residuals[1], 50) << "TIR-hosted points are observed in the TIR camera";
  int tir = 0, converged = 0;
  for (const auto& p : w.window->at(0).points) {
    if (p.cam != 1 || p.dropped) continue;
    ++tir;
    converged += std::abs(p.rho / true_rho(w, w.window->at(0), p) - 1.0) < 0.03;
  }
  ASSERT_GT(tir, 50);
  EXPECT_GT(converged, 0.8 * tir) << converged << " of " << tir << " TIR depths within 3 %";
}

/// Two keyframes with the second one's translation and every depth at 1.3x the true scale, which
/// images alone cannot tell; returns |t| of keyframe 1 after the solve (truth 0.3 m).
/// `wrong_kept`: whether the wrong prior (one_wrong) still holds a live point afterwards.
double solved_baseline(int priors, bool one_wrong, bool* wrong_kept = nullptr) {
  PlaneWindow w({"cam0"});
  Keyframe& kf0 = w.add(0, SE3());
  w.add_points(kf0, 0, 1.0 / 1.3);
  for (int i = 0; i < priors; ++i) {
    MapPoint& p = kf0.points[static_cast<size_t>(i * 7) % kf0.points.size()];
    p.rho_prior = 1.3 * p.rho;  // the metric truth
    if (one_wrong && i == 0) p.rho_prior = 2.6 * p.rho;
    p.prior_sigma = 0.02 * p.rho_prior;
    p.metric_prior = true;
  }
  const SE3 scaled(Mat3::Identity(), Vec3(0.39, 0.0, 0.0));
  w.add(1, SE3(Mat3::Identity(), Vec3(0.30, 0.0, 0.0)), {true, true}, &scaled);
  w.window->optimize();
  w.window->check_metric_priors(w.o.priors.max_disagreement_sigmas);
  w.window->optimize();
  const MapPoint& wrong = w.window->at(0).points[0];
  if (wrong_kept) *wrong_kept = !wrong.dropped && wrong.metric_prior;
  return w.window->at(1).T_w_b().translation().norm();
}

TEST(CrossWindow, MetricPriorsFixTheScaleAndAWrongOneIsRemoved) {
  EXPECT_NEAR(solved_baseline(0, false), 0.39, 0.02) << "without priors the wrong scale stays";
  EXPECT_NEAR(solved_baseline(20, false), 0.30, 0.01);
  bool wrong_kept = true;
  EXPECT_NEAR(solved_baseline(20, true, &wrong_kept), 0.30, 0.01) << "the robust loss holds against one wrong prior";
  EXPECT_FALSE(wrong_kept) << "and the wrong prior no longer holds a point (removed, or its point rejected)";
}

matching::MatchPoint prior_at(const PlaneWindow& w, const Keyframe& kf, double u, double v, double rho_factor = 1.0) {
  matching::MatchPoint m;
  m.uv_rgb = Vec2(u, v);  // the test camera has no distortion: raw = pinhole
  MapPoint probe;
  probe.patch.uv = m.uv_rgb;
  m.rho_hat = rho_factor * true_rho(w, kf, probe);
  m.sigma_rho = 0.01 * m.rho_hat;
  return m;
}

TEST(CrossWindow, PriorsReachTheirKeyframeOrAreDroppedAndCounted) {
  PlaneWindow w({"cam0", "cam3"});
  Keyframe& kf0 = w.add(0, SE3());
  w.add_points(kf0, 0, 1.0, 40);
  const size_t before = kf0.points.size();
  matching::MatchOutput r;
  r.keyframe_id = 0;
  r.priors = {prior_at(w, kf0, 100.3, 80.7), prior_at(w, kf0, 1.0, 1.0),
              prior_at(w, kf0, 56.0, 56.0), prior_at(w, kf0, 96.0, 96.0, 1.5)};  // new, border, on a point, wrong
  PriorCounters n;
  place_priors(*w.window, w.rig.cams[0], r, false, w.o, &n);
  EXPECT_EQ(n.dropped_not_metric, 4) << "an up-to-scale window takes no metric prior";
  place_priors(*w.window, w.rig.cams[0], r, true, w.o, &n);
  EXPECT_EQ(n.injected, 1);
  EXPECT_EQ(n.rejected_outside, 1);
  EXPECT_EQ(n.attached, 1);
  EXPECT_EQ(n.rejected_disagreeing, 1);
  ASSERT_EQ(kf0.points.size(), before + 1);
  EXPECT_TRUE(kf0.points.back().metric_prior);
  EXPECT_NEAR(kf0.points.back().patch.uv.x(), 100.3, 1e-9);
  // A result for a keyframe that already left the window: dropped, counted.
  r.keyframe_id = 7;
  place_priors(*w.window, w.rig.cams[0], r, true, w.o, &n);
  EXPECT_EQ(n.results_late, 1);
  EXPECT_EQ(n.dropped_marginalised, 4);
  EXPECT_EQ(n.results, 3);
  EXPECT_EQ(n.priors_received, 12);
}

matching::MatchPoint seed_at(const PlaneWindow& w, const Keyframe& kf, double u, double v, matching::RejectReason why,
                             double rho_factor = 1.0) {
  matching::MatchPoint m = prior_at(w, kf, u, v, rho_factor);
  m.sigma_rho = 0.1 * m.rho_hat;  // a far, small-disparity match: too imprecise for a prior
  m.reason = why;
  return m;
}

TEST(CrossWindow, SeedsBoundADepthOnlyWhenTheMatchIsConsistentAndTheWindowMetric) {
  PlaneWindow w({"cam0", "cam3"});
  Keyframe& kf0 = w.add(0, SE3());
  using R = matching::RejectReason;
  matching::MatchOutput r;
  r.keyframe_id = 0;
  r.seeds = {seed_at(w, kf0, 100.0, 80.0, R::kDisparityRange), seed_at(w, kf0, 120.0, 90.0, R::kDepthRange),
             seed_at(w, kf0, 130.0, 90.0, R::kEpipolar), seed_at(w, kf0, 140.0, 90.0, R::kReprojection),
             seed_at(w, kf0, 1.0, 1.0, R::kDisparityRange)};  // consistent x2, inconsistent x2, off the border
  PriorCounters n;
  EXPECT_TRUE(seed_intervals(*w.window, w.rig.cams[0], r, false, w.o, &n).empty()) << "up to scale: no metric seed";
  EXPECT_EQ(n.seeds.unusable, 5);
  const auto s = seed_intervals(*w.window, w.rig.cams[0], r, true, w.o, &n);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(n.seeds.sent, 2);
  EXPECT_EQ(n.seeds.unusable, 8);
  const double rho = r.seeds[0].rho_hat, half = w.o.priors.seed_sigmas * r.seeds[0].sigma_rho;
  EXPECT_EQ(s[0].kf_id, 0);
  EXPECT_NEAR(s[0].uv.x(), 100.0, 1e-9);
  EXPECT_NEAR(s[0].rho_min, rho - half, 1e-12);
  EXPECT_NEAR(s[0].rho_max, rho + half, 1e-12);
  r.keyframe_id = 7;  // left the window
  EXPECT_TRUE(seed_intervals(*w.window, w.rig.cams[0], r, true, w.o, &n).empty());
  r.keyframe_id = 0;
  w.o.priors.seeds = false;
  EXPECT_TRUE(seed_intervals(*w.window, w.rig.cams[0], r, true, w.o, &n).empty());
  EXPECT_EQ(n.seeds.received, 20);
  EXPECT_EQ(n.seeds.sent + n.seeds.unusable, 20);
}

TEST(CrossWindow, SeedsNarrowStartOrLeaveTheTracersImmaturePoints) {
  PlaneWindow w({"cam0", "cam3"});
  Keyframe& kf0 = w.add(0, SE3());
  const Keyframe& kf1 = w.add(1, SE3(Mat3::Identity(), Vec3(0.25, 0.0, 0.0)));
  ImmatureTracer tracer(w.rig.cams[0], 0, w.o);
  const auto& L0 = kf0.frame->cams[0].pyramid.level(0);
  auto pts = std::make_shared<std::vector<frontend::ImmaturePoint>>();
  const double lo = w.o.stereo.min_rho, hi = w.o.stereo.max_rho;
  pts->push_back(frontend::make_immature_point(L0, Vec2(100, 80), w.o.photometric.gradient_c, lo, hi));
  pts->push_back(frontend::make_immature_point(L0, Vec2(150, 100), w.o.photometric.gradient_c, 0.19, 0.21));
  Reference ref;
  ref.kf_id = 0;
  ref.frame = kf0.frame;
  ref.hosts = {{0, SE3(), Affines{}}};
  ref.new_immature = {pts, nullptr};
  tracer.update_hosts(ref);

  MapPoint probe;
  probe.patch.uv = Vec2(100, 80);
  const double rho_a = true_rho(w, kf0, probe);
  ref.new_immature.clear();
  ref.seeds = {{0, Vec2(100.5, 80.0), 0.9 * rho_a, 1.1 * rho_a},  // near point a: narrows it
               {0, Vec2(150.0, 100.0), 0.5, 0.6},                 // disjoint from point b's interval
               {0, Vec2(60.0, 120.0), 0.1, 0.3},                  // no point there: starts one
               {9, Vec2(100.0, 80.0), 0.1, 0.3}};                 // host not traced
  tracer.update_hosts(ref);
  const SeedCounters& c = tracer.seed_counters();
  EXPECT_EQ(c.narrowed, 1);
  EXPECT_EQ(c.disagreeing, 1);
  EXPECT_EQ(c.created, 1);
  EXPECT_EQ(c.host_gone, 1);
  const auto* got = tracer.points_of(0);
  ASSERT_NE(got, nullptr);
  ASSERT_EQ(got->size(), 3u);
  EXPECT_DOUBLE_EQ((*got)[0].rho_min, 0.9 * rho_a);
  EXPECT_DOUBLE_EQ((*got)[0].rho_max, 1.1 * rho_a);
  EXPECT_DOUBLE_EQ((*got)[1].rho_min, 0.19) << "a disagreeing seed leaves the point's own interval";
  EXPECT_DOUBLE_EQ((*got)[2].rho_max, 0.3);
  // The narrowed point traces to its true depth in the next frame.
  tracer.trace(*kf1.frame, kf1.T_w_b(), {0.0, 0.0});
  EXPECT_EQ((*got)[0].last, frontend::TraceStatus::kGood);
  EXPECT_NEAR((*got)[0].rho(), rho_a, 0.05 * rho_a);
}

TEST(CrossWindow, PriorsThatAgreeOnAScaleErrorStayAndAnOutlierGoes) {
  PlaneWindow w({"cam0", "cam3"});
  Keyframe& kf0 = w.add(0, SE3());
  w.add_points(kf0, 0, 0.7, 40);  // the window's depths: 30 % off in scale
  ASSERT_GE(kf0.points.size(), 12u);
  auto give_priors = [&](size_t count) {
    for (size_t i = 0; i < kf0.points.size(); ++i) {
      MapPoint& p = kf0.points[i];
      p.metric_prior = i < count;
      p.rho_prior = p.rho / 0.7;  // the truth
      p.prior_sigma = i < count ? 0.02 * p.rho_prior : 0;
      p.good_residuals = 3;
    }
  };
  give_priors(12);
  kf0.points[3].rho_prior *= 1.5;  // one wrong match
  EXPECT_EQ(w.window->check_metric_priors(4.0), 1) << "only the prior off the common ratio goes";
  EXPECT_FALSE(kf0.points[3].metric_prior);
  EXPECT_TRUE(kf0.points[0].metric_prior);
  // Too few priors for a common ratio: each is judged against its point as it is.
  give_priors(SlidingWindow::kMinPriorConsensus - 1);
  EXPECT_EQ(w.window->check_metric_priors(4.0), SlidingWindow::kMinPriorConsensus - 1);
}

}  // namespace
}  // namespace vti::estimator
