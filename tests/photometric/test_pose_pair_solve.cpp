// The window solver's per-pose-pair path (TangentJacobianCost::HasRelativePoseMap) against its
// residual-by-residual path on a small photometric window: the same normal equations up to
// rounding, so the same solution.
#include <gtest/gtest.h>

#include <random>

#include "core/backend/parameter_blocks.hpp"
#include "core/backend/schur_lm.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/photometric_cost.hpp"
#include "synthetic_images.hpp"

namespace vti::photometric {
namespace {

struct SmallWindow {
  static constexpr int kFrames = 4, kPoints = 40;
  CameraModel K;
  std::vector<cv::Mat> images;
  std::vector<GradientImage> gradients;
  std::vector<backend::PoseBlock> poses;
  std::vector<std::array<double, 2>> affine;
  std::vector<int> host;
  std::vector<HostPatch> patches;
  std::vector<double> rho;
  std::vector<std::unique_ptr<PhotometricCost>> costs;
  std::vector<std::array<int, 2>> pairs;  // point, target

  SmallWindow() {
    K.width = 160;
    K.height = 128;
    K.fx = K.fy = 120;
    K.cx = 79.5;
    K.cy = 63.5;
    // A textured plane 3 m ahead, seen from frames 0.1 m apart with a little rotation.
    const double depth = 3.0;
    std::vector<SE3> T_w_c;
    for (int k = 0; k < kFrames; ++k)
      T_w_c.emplace_back(so3::exp(Vec3(0.01 * k, 0.004 * k, -0.003 * k)), Vec3(0.1 * k, 0.02 * k, 0.0));
    for (int k = 0; k < kFrames; ++k) {
      cv::Mat img(K.height, K.width, CV_32FC1);
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x) {
          const Vec3 d = T_w_c[k].rotation() * Vec3((x - K.cx) / K.fx, (y - K.cy) / K.fy, 1.0);
          const Vec3 o = T_w_c[k].translation();
          const Vec3 X = o + (depth - o.z()) / d.z() * d;
          img.at<float>(y, x) = static_cast<float>(test::texture_value(60 * X.x(), 60 * X.y(), 3));
        }
      images.push_back(img);
      gradients.push_back(make_gradient_image(img));
      poses.push_back(backend::se3_to_block(T_w_c[k]));
      affine.push_back({0.0, 0.0});
    }
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(20, K.width - 21), uy(20, K.height - 21);
    for (int k = 0; k < kFrames; ++k)
      for (int i = 0; i < kPoints / kFrames; ++i) {
        const Vec2 uv(ux(rng), uy(rng));
        const Vec3 d = T_w_c[k].rotation() * Vec3((uv.x() - K.cx) / K.fx, (uv.y() - K.cy) / K.fy, 1.0);
        host.push_back(k);
        patches.push_back(make_host_patch(gradients[k], uv, 50.0));
        rho.push_back(d.z() / (depth - T_w_c[k].translation().z()));
      }
    PhotometricResidualSettings s;
    for (size_t p = 0; p < rho.size(); ++p)
      for (int t = 0; t < kFrames; ++t) {
        if (t == host[p]) continue;
        costs.emplace_back(new PhotometricCost(patches[p], K, K, IntensityImage::of(images[t]), SE3(), SE3(), s));
        pairs.push_back({static_cast<int>(p), t});
      }
    // Start away from the truth: every pose but the gauge, every depth, the affine parameters.
    std::mt19937 noise(9);
    std::normal_distribution<double> n01;
    for (int k = 1; k < kFrames; ++k) {
      Vec6 d;
      for (int j = 0; j < 6; ++j) d[j] = (j < 3 ? 0.01 : 0.003) * n01(noise);
      poses[k] = backend::pose_plus(poses[k], d);
      affine[k] = {0.02 * n01(noise), 1.0 * n01(noise)};
    }
    for (double& r : rho) r *= 1.0 + 0.05 * n01(noise);
  }

  backend::SchurLmSummary solve(bool pose_pairs, int threads, bool gauge) {
    backend::PoseManifold manifold;
    backend::SchurLmProblem problem;
    problem.set_relative_pose_pairs(pose_pairs);
    for (int k = 0; k < kFrames; ++k) {
      problem.add_frame_block(poses[k].data(), 7, &manifold);
      problem.add_frame_block(affine[k].data(), 2);
    }
    if (gauge) {
      problem.set_constant(poses[0].data());
    } else {
      // No constant pose (the damping holds the gauge), so that every residual takes the pair
      // path; a constant pose sends its residuals down the other one.
      problem.set_constant(affine[0].data());
    }
    for (double& r : rho) problem.add_point_block(&r, 1e-4);
    for (size_t i = 0; i < costs.size(); ++i) {
      const int p = pairs[i][0], t = pairs[i][1];
      problem.add_residual(costs[i].get(), nullptr,
                           {poses[host[p]].data(), poses[t].data(), &rho[p], affine[host[p]].data(), affine[t].data()});
    }
    backend::SchurLmOptions o;
    o.max_iterations = 8;
    o.threads = threads;
    return problem.solve(o);
  }
};

TEST(SchurLm, PosePairPathGivesTheResidualByResidualSolution) {
  for (const bool gauge : {true, false})
    for (const int threads : {1, 2}) {
      SmallWindow a, b;
      const auto sa = a.solve(true, threads, gauge);
      const auto sb = b.solve(false, threads, gauge);
      ASSERT_TRUE(sa.usable && sb.usable);
      EXPECT_LT(sa.final_cost, 0.5 * sa.initial_cost) << "the test problem must move";
      EXPECT_EQ(sa.initial_cost, sb.initial_cost);
      EXPECT_NEAR(sa.final_cost, sb.final_cost, 1e-9 * sb.final_cost) << gauge << " " << threads;
      EXPECT_EQ(sa.successful_steps, sb.successful_steps);
      for (int k = 0; k < SmallWindow::kFrames; ++k)
        for (int j = 0; j < 7; ++j) EXPECT_NEAR(a.poses[k][j], b.poses[k][j], 1e-9) << k << " " << j;
      for (size_t p = 0; p < a.rho.size(); ++p) EXPECT_NEAR(a.rho[p], b.rho[p], 1e-9 * b.rho[p]) << p;
    }
}

}  // namespace
}  // namespace vti::photometric
