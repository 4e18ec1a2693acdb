// Camera models: analytic Jacobians of project/unproject/distort against numeric ones, and
// round trips, for every distortion model.
#include <gtest/gtest.h>

#include <random>

#include "core/common/error.hpp"
#include "core/geometry/camera.hpp"
#include "tests/geometry/rig_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace vti {
namespace {

using Eigen::VectorXd;
using test::jacobians_match;
using test::numeric_jacobian;

// EuRoC cam0 (radtan), a FLIR-A65-like thermal lens with fisheye coefficients, and a plain pinhole.
std::vector<CameraModel> test_cameras() {
  CameraModel none = test::rgb_like_camera();
  none.distortion = Distortion::kNone;
  none.coeffs = {0, 0, 0, 0};
  return {test::rgb_like_camera(), test::tir_like_camera(), none};
}

std::vector<Vec3> test_points() {
  return {Vec3(0.1, -0.2, 2.0), Vec3(-0.6, 0.4, 1.5), Vec3(0.0, 0.0, 3.0), Vec3(1.0, 0.7, 2.5), Vec3(-0.3, -0.5, 0.8)};
}

TEST(Camera, ProjectJacobianMatchesNumeric) {
  for (const CameraModel& cam : test_cameras())
    for (const Vec3& p : test_points()) {
      Vec2 uv;
      Mat23 J;
      ASSERT_TRUE(cam.project(p, &uv, &J));
      auto f = [&](const VectorXd& x) -> VectorXd {
        Vec2 out;
        cam.project(Vec3(x), &out);
        return out;
      };
      EXPECT_TRUE(jacobians_match(J, numeric_jacobian(f, p), 1e-4, 1e-6))
          << distortion_name(cam.distortion) << " p=" << p.transpose();
    }
}

TEST(Camera, UnprojectJacobianMatchesNumeric) {
  for (const CameraModel& cam : test_cameras())
    for (const Vec3& p : test_points()) {
      Vec2 uv;
      ASSERT_TRUE(cam.project(p, &uv));
      Vec3 ray;
      Mat32 J;
      ASSERT_TRUE(cam.unproject(uv, &ray, &J));
      auto f = [&](const VectorXd& x) -> VectorXd {
        Vec3 out;
        EXPECT_TRUE(cam.unproject(Vec2(x), &out));
        return out;
      };
      EXPECT_TRUE(jacobians_match(J, numeric_jacobian(f, uv, 1e-4), 1e-7, 1e-5))
          << distortion_name(cam.distortion) << " uv=" << uv.transpose();
    }
}

TEST(Camera, DistortJacobianMatchesNumeric) {
  for (const CameraModel& cam : test_cameras())
    for (const Vec3& p : test_points()) {
      const Vec2 xn = p.head<2>() / p.z();
      Mat2 J;
      cam.distort(xn, &J);
      auto f = [&](const VectorXd& x) -> VectorXd { return cam.distort(Vec2(x)); };
      EXPECT_TRUE(jacobians_match(J, numeric_jacobian(f, xn), 1e-7)) << distortion_name(cam.distortion);
    }
}

TEST(Camera, PixelRoundTripOverTheImage) {
  for (const CameraModel& cam : test_cameras()) {
    double worst = 0;
    for (int v = 0; v < cam.height; v += 16)
      for (int u = 0; u < cam.width; u += 16) {
        Vec3 ray;
        ASSERT_TRUE(cam.unproject(Vec2(u, v), &ray)) << u << "," << v;
        EXPECT_DOUBLE_EQ(ray.z(), 1.0);
        Vec2 back;
        ASSERT_TRUE(cam.project(ray * 3.7, &back));
        worst = std::max(worst, (back - Vec2(u, v)).norm());
      }
    EXPECT_LT(worst, 1e-6) << distortion_name(cam.distortion);
  }
}

TEST(Camera, PointRoundTripAndBehindCamera) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(0.5, 20.0);
  for (const CameraModel& cam : test_cameras()) {
    for (int i = 0; i < 200; ++i) {
      const double depth = z(rng);
      const Vec3 p(xy(rng) * depth, xy(rng) * depth, depth);
      Vec2 uv;
      ASSERT_TRUE(cam.project(p, &uv));
      Vec3 ray;
      ASSERT_TRUE(cam.unproject(uv, &ray));
      EXPECT_LT((ray * depth - p).norm(), 1e-7 * depth);
    }
    Vec2 uv;
    EXPECT_FALSE(cam.project(Vec3(0.1, 0.1, -1.0), &uv));
    EXPECT_FALSE(cam.project(Vec3(0.1, 0.1, 0.0), &uv));
  }
}

TEST(Camera, ScaledKeepsPixelCentreConvention) {
  for (const CameraModel& cam : test_cameras()) {
    const CameraModel half = cam.scaled(0.5);
    EXPECT_EQ(half.width, cam.width / 2);
    for (const Vec3& p : test_points()) {
      Vec2 uv, uv_half;
      ASSERT_TRUE(cam.project(p, &uv));
      ASSERT_TRUE(half.project(p, &uv_half));
      EXPECT_LT((uv_half - ((uv.array() + 0.5) * 0.5 - 0.5).matrix()).norm(), 1e-9);
    }
  }
}

TEST(Camera, DistortionNames) {
  EXPECT_EQ(parse_distortion("radtan"), Distortion::kRadtan);
  EXPECT_EQ(parse_distortion("radial-tangential"), Distortion::kRadtan);
  EXPECT_EQ(parse_distortion("equidistant"), Distortion::kEquidistant);
  EXPECT_EQ(parse_distortion("none"), Distortion::kNone);
  EXPECT_THROW(parse_distortion("fov"), Error);
  EXPECT_EQ(distortion_name(Distortion::kEquidistant), "equidistant");
}

}  // namespace
}  // namespace vti
