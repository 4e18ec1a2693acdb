// Two-view triangulation: exactness without noise, first-order sigma against Monte Carlo and
// against the rectified-stereo formula, and the failure cases.
#include <gtest/gtest.h>

#include <random>

#include "core/geometry/triangulate.hpp"
#include "tests/geometry/rig_fixture.hpp"

namespace vti {
namespace {

TEST(Triangulate, ExactWithoutNoiseAcrossDifferentCameras) {
  const CameraModel ca = test::rgb_like_camera(), cb = test::tir_like_camera();
  const SE3 T_a_b = test::T_b_left().inverse() * test::T_b_right();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.5, 0.5), depth(1.0, 30.0);
  int n = 0;
  for (int i = 0; i < 300; ++i) {
    const double z = depth(rng);
    const Vec3 p(ux(rng) * z, ux(rng) * 0.7 * z, z);
    Vec2 ua, ub;
    if (!ca.project(p, &ua) || !ca.in_image(ua) || !cb.project(T_a_b.inverse() * p, &ub) || !cb.in_image(ub)) continue;
    const Triangulation t = triangulate(ca, ua, cb, ub, T_a_b, 0.5);
    ASSERT_TRUE(t.ok) << p.transpose();
    EXPECT_LT((t.p_a - p).norm(), 1e-6 * z);
    EXPECT_NEAR(t.inv_depth, 1.0 / z, 1e-9);
    EXPECT_LT(t.reprojection_px, 1e-6);
    EXPECT_GT(t.inv_depth_sigma, 0);
    Vec3 ra, rb, p_dlt;
    ca.unproject(ua, &ra);
    cb.unproject(ub, &rb);
    ASSERT_TRUE(triangulate_dlt(ra, rb, T_a_b, &p_dlt));
    EXPECT_LT((p_dlt - p).norm(), 1e-6 * z);
    ++n;
  }
  EXPECT_GT(n, 100);
}

TEST(Triangulate, SigmaMatchesMonteCarlo) {
  const CameraModel ca = test::rgb_like_camera(), cb = test::tir_like_camera();
  const SE3 T_a_b = test::T_b_left().inverse() * test::T_b_right();
  const Vec3 p(0.4, -0.3, 6.0);
  Vec2 ua, ub;
  ASSERT_TRUE(ca.project(p, &ua));
  ASSERT_TRUE(cb.project(T_a_b.inverse() * p, &ub));
  const double sigma = 0.5;
  const Triangulation nominal = triangulate(ca, ua, cb, ub, T_a_b, sigma);
  ASSERT_TRUE(nominal.ok);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, sigma);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    const Triangulation t = triangulate(ca, ua + Vec2(noise(rng), noise(rng)), cb, ub + Vec2(noise(rng), noise(rng)), T_a_b, sigma);
    if (!t.ok) continue;
    sum += t.inv_depth;
    sum2 += t.inv_depth * t.inv_depth;
    ++n;
  }
  ASSERT_GT(n, 2900);
  const double mean = sum / n, std_emp = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0 / p.z(), 3 * std_emp / std::sqrt(n) + 1e-4);
  EXPECT_NEAR(nominal.inv_depth_sigma / std_emp, 1.0, 0.1) << "predicted " << nominal.inv_depth_sigma << " empirical " << std_emp;
  // Linear in the pixel sigma.
  EXPECT_NEAR(triangulate(ca, ua, cb, ub, T_a_b, 2 * sigma).inv_depth_sigma, 2 * nominal.inv_depth_sigma, 1e-12);
  EXPECT_NEAR(nominal.depth_sigma, nominal.inv_depth_sigma * p.z() * p.z(), 1e-9);
}

// For an ideal rectified pair the two-view result reduces to rho = d/(fB), sigma = sqrt(2) sigma/(fB):
// only the two u coordinates carry depth, and the disparity's noise is that of a difference.
TEST(Triangulate, AgreesWithTheRectifiedStereoShortcut) {
  CameraModel cam;
  cam.width = 640;
  cam.height = 512;
  cam.fx = cam.fy = 400;
  cam.cx = 319.5;
  cam.cy = 255.5;
  const double B = 0.3, sigma = 0.7;
  const SE3 T_l_r(Quat::Identity(), Vec3(B, 0, 0));
  for (const Vec3& p : {Vec3(0, 0, 4.0), Vec3(1.0, -0.5, 8.0), Vec3(-2.0, 1.0, 15.0)}) {
    Vec2 ul, ur;
    cam.project(p, &ul);
    cam.project(p - Vec3(B, 0, 0), &ur);
    const Triangulation t = triangulate(cam, ul, cam, ur, T_l_r, sigma);
    ASSERT_TRUE(t.ok);
    const InverseDepth s = inverse_depth_from_disparity(ul.x() - ur.x(), cam.fx, B, std::sqrt(2.0) * sigma);
    EXPECT_NEAR(s.rho, 1.0 / p.z(), 1e-12);
    EXPECT_NEAR(t.inv_depth, s.rho, 1e-9);
    EXPECT_NEAR(t.inv_depth_sigma / s.sigma, 1.0, 0.01) << p.transpose();
  }
  const InverseDepth s = inverse_depth_from_disparity(12.0, 400.0, 0.3, 0.5);
  EXPECT_DOUBLE_EQ(s.rho, 0.1);
  EXPECT_DOUBLE_EQ(s.sigma, 0.5 / 120.0);
}

TEST(Triangulate, FailsOnParallelRaysAndPointsBehind) {
  CameraModel cam;
  cam.width = 640;
  cam.height = 512;
  cam.fx = cam.fy = 400;
  cam.cx = 319.5;
  cam.cy = 255.5;
  const SE3 T_l_r(Quat::Identity(), Vec3(0.3, 0, 0));
  // Same pixel in both views: zero disparity, a point at infinity.
  EXPECT_FALSE(triangulate(cam, Vec2(300, 200), cam, Vec2(300, 200), T_l_r, 0.5).ok);
  // Negative disparity: the rays meet behind the cameras.
  EXPECT_FALSE(triangulate(cam, Vec2(300, 200), cam, Vec2(320, 200), T_l_r, 0.5).ok);
  // Rows 20 px apart cannot be explained by one point.
  EXPECT_FALSE(triangulate(cam, Vec2(300, 200), cam, Vec2(280, 220), T_l_r, 0.5).ok);
}

}  // namespace
}  // namespace vti
