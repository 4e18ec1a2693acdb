// Rectification and triangulation of the cross-spectral pair: exact on noise-free synthetic
// projections, and each gate fires on the case it exists for.
#include <gtest/gtest.h>

#include <random>

#include "core/matching/cpu_matcher.hpp"
#include "core/matching/stereo_rectifier.hpp"
#include "core/matching/triangulation.hpp"
#include "synthetic_rig.hpp"

namespace vti::matching {
namespace {

using test::make_rgb_cam;
using test::make_tir_cam;

// Projects a point given in cam0 coordinates into both raw images.
bool project_pair(const StereoRectifier& rect, const Vec3& X_c0, Correspondence* c) {
  const Vec3 X_c3 = rect.T_l_r().inverse() * X_c0;
  return rect.left().model.project(X_c0, &c->uv_rgb) && rect.right().model.project(X_c3, &c->uv_tir) &&
         rect.left().model.in_image(c->uv_rgb) && rect.right().model.in_image(c->uv_tir);
}

TEST(StereoRectifier, PointsShareARowAndDisparityIsFbOverDepth) {
  const StereoRectifier rect(make_rgb_cam(), make_tir_cam());
  EXPECT_NEAR(rect.baseline_m(), 0.3, 0.01);
  EXPECT_NEAR(rect.focal_px(), 450.5, 1e-9);  // the TIR camera's (fx + fy) / 2, the coarser sampling
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-3, 3), uz(2, 30);
  int tested = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 X(ux(rng), ux(rng) * 0.6, uz(rng));
    Correspondence c;
    if (!project_pair(rect, X, &c)) continue;
    Vec2 l, r;
    ASSERT_TRUE(rect.left_to_rect(c.uv_rgb, &l));
    ASSERT_TRUE(rect.right_to_rect(c.uv_tir, &r));
    EXPECT_NEAR(l.y(), r.y(), 1e-6);
    const double Z_rect = (rect.R_rl_l() * X).z();
    EXPECT_NEAR(l.x() - r.x(), rect.fb() / Z_rect, 1e-6);
    Vec2 back;
    ASSERT_TRUE(rect.rect_to_left(l, &back));
    EXPECT_NEAR((back - c.uv_rgb).norm(), 0.0, 1e-6);
    ++tested;
  }
  EXPECT_GT(tested, 50);
}

TEST(StereoRectifier, RectifiedImagesAreRowAligned) {
  // A bright dot seen by both cameras lands on the same rectified row after remapping.
  const StereoRectifier rect(make_rgb_cam(), make_tir_cam());
  const Vec3 X(0.4, -0.3, 6.0);
  Correspondence c;
  ASSERT_TRUE(project_pair(rect, X, &c));
  auto dot_image = [](const CameraModel& m, const Vec2& uv) {
    cv::Mat img(m.height, m.width, CV_8UC1, cv::Scalar(0));
    for (int y = -3; y <= 3; ++y)
      for (int x = -3; x <= 3; ++x) {
        const double w = std::exp(-((x + std::round(uv.x()) - uv.x()) * (x + std::round(uv.x()) - uv.x()) +
                                    (y + std::round(uv.y()) - uv.y()) * (y + std::round(uv.y()) - uv.y())) / 2.0);
        img.at<uint8_t>(static_cast<int>(std::round(uv.y())) + y, static_cast<int>(std::round(uv.x())) + x) =
            static_cast<uint8_t>(255 * w);
      }
    return img;
  };
  const cv::Mat l = rect.rectify_left(dot_image(rect.left().model, c.uv_rgb));
  const cv::Mat r = rect.rectify_right(dot_image(rect.right().model, c.uv_tir));
  cv::Point pl, pr;
  cv::minMaxLoc(l, nullptr, nullptr, nullptr, &pl);
  cv::minMaxLoc(r, nullptr, nullptr, nullptr, &pr);
  EXPECT_LE(std::abs(pl.y - pr.y), 1);
  EXPECT_NEAR(pl.x - pr.x, rect.fb() / (rect.R_rl_l() * X).z(), 1.5);
}

TEST(Triangulation, RecoversInverseDepthAndSigma) {
  const StereoRectifier rect(make_rgb_cam(), make_tir_cam());
  TriangulationOptions opt;
  opt.max_rel_sigma = 0;  // far points too: this checks the geometry, not the precision gate
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-3, 3), uz(1.5, 40);
  int priors = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 X(ux(rng), ux(rng) * 0.6, uz(rng));
    Correspondence c;
    if (!project_pair(rect, X, &c)) continue;
    const MatchPoint p = triangulate_match(c, rect, opt);
    ASSERT_TRUE(p.is_prior()) << reject_reason_name(p.reason);
    EXPECT_NEAR(p.rho_hat, 1.0 / X.z(), 1e-7);
    EXPECT_LT(p.epipolar_error_px, 1e-6);
    EXPECT_LT(p.reprojection_error_px, 1e-5);
    // sigma_rho = sigma_d * d rho / d d: check by moving the TIR pixel one sigma along the row.
    Vec2 r;
    ASSERT_TRUE(rect.right_to_rect(c.uv_tir, &r));
    Correspondence c2 = c;
    ASSERT_TRUE(rect.rect_to_right(r - Vec2(opt.sigma_disparity_px, 0), &c2.uv_tir));
    const MatchPoint p2 = triangulate_match(c2, rect, opt);
    EXPECT_NEAR(p2.rho_hat - p.rho_hat, p.sigma_rho, 1e-6 * p.sigma_rho + 1e-9);
    ++priors;
  }
  EXPECT_GT(priors, 50);
}

TEST(Triangulation, EachGateRejectsWithItsReason) {
  const StereoRectifier rect(make_rgb_cam(), make_tir_cam());
  TriangulationOptions opt;
  opt.min_depth_m = 1.0;
  opt.max_depth_m = 20.0;
  opt.max_rel_sigma = 0;  // checked separately below
  Correspondence c;
  ASSERT_TRUE(project_pair(rect, Vec3(0.2, 0.1, 5.0), &c));
  ASSERT_TRUE(triangulate_match(c, rect, opt).is_prior());
  auto shifted = [&](double dx, double dy) {
    Vec2 r;
    EXPECT_TRUE(rect.right_to_rect(c.uv_tir, &r));
    Correspondence o = c;
    EXPECT_TRUE(rect.rect_to_right(r + Vec2(dx, dy), &o.uv_tir));
    return triangulate_match(o, rect, opt);
  };
  EXPECT_EQ(shifted(0, 3.0).reason, RejectReason::kEpipolar);
  EXPECT_EQ(shifted(0, 1.0).reason, RejectReason::kNone);  // under the 1.5 px gate
  const double d = rect.fb() / 5.0;
  EXPECT_EQ(shifted(d + 5.0, 0).reason, RejectReason::kNegativeDepth);  // rays cross behind
  EXPECT_EQ(shifted(d - 0.5, 0).reason, RejectReason::kDisparityRange);  // d = 0.5 px < 1 px
  EXPECT_EQ(shifted(d - 5.0, 0).reason, RejectReason::kDepthRange);      // d = 5 px: 27 m > 20 m
  // Precision gate: sigma_d / d = 0.5 / 5 = 10% > 5%, so d = 5 px is a disparity-range seed.
  opt.max_rel_sigma = 0.05;
  EXPECT_EQ(shifted(d - 5.0, 0).reason, RejectReason::kDisparityRange);
  EXPECT_EQ(shifted(d - 3.0, 0).reason, RejectReason::kDisparityRange);   // d = 3 px
  EXPECT_EQ(shifted(d - 12.0, 0).reason, RejectReason::kNone);            // d = 12 px >= 0.5 / 0.05
  ASSERT_GT(d, 10.0);
  EXPECT_EQ(shifted(0, 0).reason, RejectReason::kNone);  // d = fB / 5 m, 20% above the floor
  opt.max_rel_sigma = 0;
  opt.max_reprojection_px = 0.2;
  EXPECT_EQ(shifted(0, 1.0).reason, RejectReason::kReprojection);  // 0.5 px in each view
  // The seed still carries its triangulated depth for later initialisation.
  EXPECT_GT(shifted(0, 3.0).rho_hat, 0.0);

  MatchSet set;
  set.matches = {c, c};
  set.matches[1].uv_tir.y() += 4.0;
  std::vector<MatchPoint> priors, seeds;
  triangulate_matches(set, rect, TriangulationOptions{}, &priors, &seeds);
  ASSERT_EQ(priors.size(), 1u);
  ASSERT_EQ(seeds.size(), 1u);
  EXPECT_EQ(seeds[0].reason, RejectReason::kEpipolar);
}

}  // namespace
}  // namespace vti::matching
