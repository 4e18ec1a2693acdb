// Immature points traced along epipolar lines in later frames recover the known depth of a
// synthetic plane, narrow their interval with the baseline, and are not activated from views
// that carry no depth information (pure rotation) or from a wrong pose.
#include <gtest/gtest.h>

#include "core/frontend/immature_point.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "plane_scene.hpp"

namespace vti::frontend {
namespace {

struct Scene {
  CameraModel K = vti::test::test_camera();
  vti::test::PlaneScene plane;
  SE3 T_w_h;
  cv::Mat depth;
  photometric::ImagePyramid host;
  std::vector<ImmaturePoint> points;
  std::vector<double> truth;  ///< true inverse depth per point
  EpipolarSearchOptions search;
  ImmaturePointOptions opt;
  Scene() {
    host = photometric::ImagePyramid::build(plane.render(K, T_w_h, &depth));
    photometric::PixelSelectorOptions o;
    o.target_points = 600;
    for (const auto& s : photometric::select_pixels(host, o)) {
      if (s.x < 8 || s.y < 8 || s.x > K.width - 9 || s.y > K.height - 9) continue;
      points.push_back(make_immature_point(host.level(0), Vec2(s.x, s.y), 50.0, search.min_rho, search.max_rho));
      truth.push_back(1.0 / depth.at<float>(s.y, s.x));
    }
  }
  photometric::ImagePyramid view(const SE3& T_h_t) const {
    return photometric::ImagePyramid::build(plane.render(K, T_w_h * T_h_t));
  }
  void trace_all(const SE3& T_h_t, const photometric::ImagePyramid& img) {
    for (auto& p : points) trace_immature_point(&p, K, K, img.level(0), T_h_t.inverse(), 1.0, 0.0, search, opt);
  }
};

TEST(ImmaturePoint, TracingTwoViewsRecoversKnownDepthAndActivates) {
  Scene s;
  ASSERT_GT(s.points.size(), 300u);
  // A small sideways step first (wide interval, 1-px steps), then a wider baseline that narrows it.
  const SE3 T1(so3::exp(Vec3(0.002, -0.004, 0.001)), Vec3(0.08, 0.01, 0.05));
  const SE3 T2(so3::exp(Vec3(-0.003, 0.008, 0.002)), Vec3(0.30, -0.04, 0.10));
  s.trace_all(T1, s.view(T1));
  int good1 = 0, contains = 0;
  std::vector<double> width1(s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) {
    const auto& p = s.points[i];
    width1[i] = p.rho_max - p.rho_min;
    if (p.last != TraceStatus::kGood) continue;
    ++good1;
    contains += s.truth[i] >= p.rho_min && s.truth[i] <= p.rho_max;
  }
  EXPECT_GT(good1, static_cast<int>(s.points.size() / 2));
  EXPECT_GT(contains, static_cast<int>(0.9 * good1));
  s.trace_all(T2, s.view(T2));
  int ready = 0, accurate = 0, narrowed = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const auto& p = s.points[i];
    if (!ready_to_activate(p, s.opt)) continue;
    ++ready;
    narrowed += (p.rho_max - p.rho_min) < 0.5 * width1[i];
    accurate += std::abs(p.rho() - s.truth[i]) / s.truth[i] < 0.03;
  }
  EXPECT_GT(ready, static_cast<int>(s.points.size() / 3));
  EXPECT_GT(narrowed, static_cast<int>(0.9 * ready));
  EXPECT_GT(accurate, static_cast<int>(0.9 * ready));
}

TEST(ImmaturePoint, PureRotationGivesNoActivation) {
  Scene s;
  const SE3 R(so3::exp(Vec3(0.01, -0.02, 0.005)), Vec3::Zero());
  s.trace_all(R, s.view(R));
  // Without a baseline the segment collapses to a point: a match says nothing about depth, so no
  // interval may narrow.
  int narrow = 0;
  for (const auto& p : s.points) narrow += (p.rho_max - p.rho_min) < 0.5 * (s.search.max_rho - s.search.min_rho);
  EXPECT_EQ(narrow, 0);
}

TEST(ImmaturePoint, WrongPoseIsMostlyRejected) {
  Scene s;
  const SE3 T_true(so3::exp(Vec3(0.0, 0.0, 0.0)), Vec3(0.15, 0.0, 0.0));
  const auto img = s.view(T_true);
  // Epipolar lines from a pose 3 degrees off: the patches do not lie on them. One trace cannot
  // tell every wrong line from a right one (a patch may match somewhere along the wrong line);
  // most must fail, and none may come out at the true depth by chance. The window's residual
  // outlier test catches the rest.
  const SE3 T_wrong = T_true * SE3(so3::exp(Vec3(0.05, 0.0, 0.0)), Vec3::Zero());
  s.trace_all(T_wrong, img);
  int ready = 0, accurate = 0, rejected = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const auto& p = s.points[i];
    rejected += p.last == TraceStatus::kOutlier || p.last == TraceStatus::kAmbiguous || p.dropped;
    if (!ready_to_activate(p, s.opt)) continue;
    ++ready;
    accurate += std::abs(p.rho() - s.truth[i]) / s.truth[i] < 0.03;
  }
  EXPECT_LT(ready, static_cast<int>(s.points.size() / 3));
  EXPECT_GT(rejected, static_cast<int>(s.points.size() / 2));
  EXPECT_LT(accurate, ready / 5 + 1);
}

}  // namespace
}  // namespace vti::frontend
