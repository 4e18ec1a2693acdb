// Rendering geometry: the binned renderer agrees with brute-force ray casting, a rendered surface
// point projects back where the camera model says, and depth agrees between stereo views.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sequences/render.hpp"
#include "sequences/rig.hpp"
#include "sequences/route.hpp"
#include "sequences/scene.hpp"
#include "sequences/trajectory.hpp"

namespace vti::sequences {
namespace {

struct World {
  SequenceSpec spec;
  Profile profile;
  Route route;
  PlatformTrajectory traj;
  Scene scene;
  Calibration calib;
  World(const std::string& name, double scale)
      : spec(scaled_spec(sequence_spec(name), profile_by_name("quick", name))),
        profile(profile_by_name("quick", name)),
        route(Route::build(spec)),
        traj(spec, profile, route, 1),
        scene(build_scene(spec, route, 1)),
        calib(make_rig(scale)) {}
  SE3 T_w_c(int cam, double t) const { return traj.state(t).T_w_b * calib.cameras[cam].T_b_c; }
};

// Samples a rendered depth map at the nearest pixel; false where the neighbourhood is not smooth.
bool smooth_depth(const cv::Mat& depth, const Vec2& uv, double* d) {
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  if (u < 1 || v < 1 || u >= depth.cols - 1 || v >= depth.rows - 1) return false;
  float lo = 1e9f, hi = 0;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) lo = std::min(lo, depth.at<float>(v + dv, u + du)), hi = std::max(hi, depth.at<float>(v + dv, u + du));
  if (lo <= 0 || hi > 1.02f * lo) return false;
  *d = depth.at<float>(v, u);
  return true;
}

TEST(Render, BinnedRendererMatchesBruteForce) {
  for (const char* name : {"DAY-OUT", "INOUT-TRANS"}) {
    World w(name, 0.25);
    for (int cam : {0, 2}) {
      CameraRenderer r(w.calib.cameras[cam]);
      const SE3 T = w.T_w_c(cam, 6.0);
      RenderOutput out;
      r.render(w.scene, make_lighting(w.scene, T.translation(), 1), T, false, &out);
      int checked = 0, agree = 0, sky = 0;
      for (int v = 0; v < out.depth.rows; v += 3)
        for (int u = 0; u < out.depth.cols; u += 3) {
          Vec3 ray;
          ASSERT_TRUE(w.calib.cameras[cam].model.unproject(Vec2(u, v), &ray));
          ray /= ray.z();
          Hit hit;
          const bool any = CameraRenderer::trace_brute(w.scene, T.translation(), T.rotation() * ray, &hit);
          const float d = out.depth.at<float>(v, u);
          ++checked;
          if (!any) {
            sky += d == 0.f;
            agree += d == 0.f;
          } else {
            agree += std::abs(d - hit.t) < 1e-4 * hit.t;
          }
        }
      EXPECT_EQ(agree, checked) << name << " cam" << cam;
      EXPECT_LT(sky, checked) << "camera sees only sky";
    }
  }
}

TEST(Render, SurfacePointsProjectWhereDepthSays) {
  World w("DAY-OUT", 0.25);
  const double t = 8.0;
  RenderOutput out[4];
  for (int c = 0; c < 4; ++c) {
    CameraRenderer r(w.calib.cameras[c]);
    const SE3 T = w.T_w_c(c, t);
    r.render(w.scene, make_lighting(w.scene, T.translation(), 1), T, false, &out[c]);
  }
  for (int a = 0; a < 4; ++a) {
    const auto& ca = w.calib.cameras[a];
    const SE3 T_w_a = w.T_w_c(a, t);
    for (int b = 0; b < 4; ++b) {
      const auto& cb = w.calib.cameras[b];
      const SE3 T_b_w = w.T_w_c(b, t).inverse();
      int tested = 0, ok = 0;
      for (int v = 2; v < ca.model.height - 2; v += 4)
        for (int u = 2; u < ca.model.width - 2; u += 4) {
          const double d = out[a].depth.at<float>(v, u);
          if (d <= 0 || d > 40) continue;
          Vec3 ray;
          ASSERT_TRUE(ca.model.unproject(Vec2(u, v), &ray));
          const Vec3 p_a = ray / ray.z() * d;
          if (a == b) {
            // Back into the same camera: exactly the pixel (renderer rays = the model's unproject).
            Vec2 uv;
            ASSERT_TRUE(ca.model.project(p_a, &uv));
            EXPECT_LT((uv - Vec2(u, v)).norm(), 1e-3);
            continue;
          }
          const Vec3 p_b = T_b_w * (T_w_a * p_a);
          Vec2 uv;
          if (!cb.model.project(p_b, &uv) || !cb.model.in_image(uv, 2)) continue;
          double db;
          if (!smooth_depth(out[b].depth, uv, &db)) continue;
          if (db < 0.9 * p_b.z()) continue;  // occluded in b (something nearer in front)
          ++tested;
          ok += std::abs(db - p_b.z()) < 0.02 * p_b.z() + 0.01;
        }
      if (a == b) continue;
      EXPECT_GT(tested, 50) << "cam" << a << "->cam" << b;
      EXPECT_GT(ok, 0.97 * tested) << "cam" << a << "->cam" << b << ": " << ok << "/" << tested;
    }
  }
}

TEST(Render, StereoDepthConsistentAndExtrinsicsMatter) {
  // A deliberately wrong extrinsic (2 deg tilt of cam1) must break the agreement that the true
  // one gives: the check above is not vacuous.
  World w("DAY-OUT", 0.25);
  const double t = 8.0;
  auto agreement = [&](const SE3& T_b_c1) {
    CameraCalibration c0 = w.calib.cameras[0], c1 = w.calib.cameras[1];
    RenderOutput o0, o1;
    const SE3 T0 = w.traj.state(t).T_w_b * c0.T_b_c;
    const SE3 T1 = w.traj.state(t).T_w_b * c1.T_b_c;
    CameraRenderer(c0).render(w.scene, make_lighting(w.scene, T0.translation(), 1), T0, false, &o0);
    CameraRenderer(c1).render(w.scene, make_lighting(w.scene, T1.translation(), 1), T1, false, &o1);
    const SE3 T1_assumed_inv = (w.traj.state(t).T_w_b * T_b_c1).inverse();
    int tested = 0;
    std::vector<double> rel;
    for (int v = 2; v < o0.depth.rows - 2; v += 3)
      for (int u = 2; u < o0.depth.cols - 2; u += 3) {
        const double d = o0.depth.at<float>(v, u);
        if (d <= 0 || d > 40) continue;
        Vec3 ray;
        c0.model.unproject(Vec2(u, v), &ray);
        const Vec3 p1 = T1_assumed_inv * (T0 * (ray / ray.z() * d));
        Vec2 uv;
        double d1;
        if (!c1.model.project(p1, &uv) || !smooth_depth(o1.depth, uv, &d1)) continue;
        ++tested;
        rel.push_back(std::abs(d1 - p1.z()) / p1.z());
      }
    // Median relative depth error: robust to the few occluded points.
    if (rel.empty()) return 1.0;
    std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
    return rel[rel.size() / 2];
  };
  const SE3 truth = w.calib.cameras[1].T_b_c;
  const SE3 wrong = truth * SE3(so3::exp_quat(Vec3(2.0 * M_PI / 180, 0, 0)), Vec3::Zero());
  const double good = agreement(truth), bad = agreement(wrong);
  EXPECT_LT(good, 0.002);
  EXPECT_GT(bad, 5 * good + 0.005);
}

}  // namespace
}  // namespace vti::sequences
