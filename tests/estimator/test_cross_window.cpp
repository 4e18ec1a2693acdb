// The cross-spectral window: points hosted in the TIR camera are observed in the TIR camera of
// the other keyframes only, and not in a keyframe whose TIR image is missing (NUC fallback);
// metric inverse-depth priors fix the scale a visual window cannot see, and a wrong one is
// removed; the matcher's priors reach their keyframe or are dropped and counted.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace vti::estimator
