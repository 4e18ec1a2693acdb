// The monocular visual bootstrap recovers the translation direction of a known motion over a
// textured plane (rotation given, as the gyro gives it), and waits while there is no parallax.
#include <gtest/gtest.h>

#include "core/init/visual_bootstrap.hpp"
#include "tests/frontend/plane_scene.hpp"

namespace vti::init {
namespace {

TEST(VisualBootstrap, RecoversTranslationDirectionOfKnownMotion) {
  const CameraModel K = vti::test::test_camera();
  vti::test::PlaneScene plane;
  VisualBootstrapOptions o;
  o.min_parallax_deg = 2.3;  // 10 px at f = 250 px
  VisualBootstrap vb(K, o);
  vb.start(plane.render(K, SE3()), 0);
  ASSERT_TRUE(vb.started());
  // Camera moving forward-right and turning slightly, 12 frames.
  const Vec3 v(0.05, 0.01, 0.12);
  const Vec3 w(0.001, 0.004, -0.002);
  VisualBootstrap::Result r;
  SE3 T_w_c;
  int frames = 0;
  for (int k = 1; k <= 30 && r.state != VisualBootstrap::State::kReady; ++k) {
    T_w_c = SE3(so3::exp(w * k), v * k);
    r = vb.add_frame(plane.render(K, T_w_c), T_w_c.rotation().transpose());
    frames = k;
  }
  ASSERT_EQ(r.state, VisualBootstrap::State::kReady) << r.message;
  EXPECT_GT(frames, 1);  // not ready before there is parallax
  const Vec3 t_true = T_w_c.inverse().translation().normalized();
  EXPECT_GT(r.T_1_0.translation().normalized().dot(t_true), std::cos(2.0 * M_PI / 180.0)) << r.T_1_0.translation().transpose();
  EXPECT_GT(r.inliers, 40);
  // Inverse depths at unit baseline: the plane is ~5 m away, the baseline |v| * frames.
  ASSERT_FALSE(r.rho.empty());
  std::vector<double> rho = r.rho;
  std::nth_element(rho.begin(), rho.begin() + rho.size() / 2, rho.end());
  const double baseline = (v * frames).norm();
  EXPECT_NEAR(rho[rho.size() / 2] / baseline, 1.0 / 5.0, 0.05);
}

TEST(VisualBootstrap, PureRotationNeverBecomesReady) {
  const CameraModel K = vti::test::test_camera();
  vti::test::PlaneScene plane;
  VisualBootstrap vb(K, VisualBootstrapOptions{});
  vb.start(plane.render(K, SE3()), 0);
  for (int k = 1; k <= 10; ++k) {
    const SE3 T_w_c(so3::exp(Vec3(0.0, 0.01 * k, 0.0)), Vec3::Zero());
    const auto r = vb.add_frame(plane.render(K, T_w_c), T_w_c.rotation().transpose());
    EXPECT_NE(r.state, VisualBootstrap::State::kReady) << k;
  }
}

}  // namespace
}  // namespace vti::init
