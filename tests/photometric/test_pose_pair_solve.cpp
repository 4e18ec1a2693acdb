// The window solver's per-pose-pair path (TangentJacobianCost::HasRelativePoseMap) against its
// residual-by-residual path on a small photometric window: the same normal equations up to
// rounding, so the same solution.
#include <gtest/gtest.h>

#include <random>

#include <ceres/loss_function.h>

#include "core/backend/marginalization.hpp"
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

/// A cost's ambient face alone: hides TangentJacobianCost, so marginalisation takes the
/// Evaluate x PlusJacobian path.
class AmbientOnly : public ceres::CostFunction {
 public:
  explicit AmbientOnly(const ceres::CostFunction& c) : c_(c) {
    set_num_residuals(c.num_residuals());
    *mutable_parameter_block_sizes() = c.parameter_block_sizes();
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override { return c_.Evaluate(p, r, J); }

 private:
  const ceres::CostFunction& c_;
};

TEST(Marginalization, TangentFaceOfThePhotometricCostEqualsTheAmbientPath) {
  // Marginalise frame 0 (pose, affine) and its points from the small window, once with the
  // photometric costs' tangent Jacobians and once through their ambient ones: the same prior.
  SmallWindow w;
  backend::PoseManifold manifold;
  ceres::HuberLoss huber(5.0);
  std::vector<std::unique_ptr<AmbientOnly>> ambient;
  auto prior = [&](bool tangent, Eigen::MatrixXd* H, Eigen::VectorXd* g) {
    backend::MarginalizationInfo info;
    std::vector<double*> drop = {w.poses[0].data(), w.affine[0].data()};
    for (size_t i = 0; i < w.costs.size(); ++i) {
      const int p = w.pairs[i][0], t = w.pairs[i][1];
      if (w.host[p] != 0 && t != 0) continue;
      const ceres::CostFunction* c = w.costs[i].get();
      if (!tangent) {
        ambient.push_back(std::make_unique<AmbientOnly>(*c));
        c = ambient.back().get();
      }
      info.add_residual_block(c, i % 2 ? &huber : nullptr,
                              {w.poses[w.host[p]].data(), w.poses[t].data(), &w.rho[p], w.affine[w.host[p]].data(),
                               w.affine[t].data()});
    }
    for (size_t p = 0; p < w.rho.size(); ++p)
      if (w.host[p] == 0) drop.push_back(&w.rho[p]);
    for (auto& pose : w.poses) info.set_manifold(pose.data(), &manifold);
    ASSERT_TRUE(info.marginalize(drop));
    *H = info.schur_hessian();
    *g = info.schur_gradient();
  };
  Eigen::MatrixXd H_t, H_a;
  Eigen::VectorXd g_t, g_a;
  prior(true, &H_t, &g_t);
  prior(false, &H_a, &g_a);
  ASSERT_EQ(H_t.rows(), 3 * (6 + 2) + 30);  // frames 1-3 and the 30 points they host
  EXPECT_GT(H_t.norm(), 0);
  EXPECT_LT((H_t - H_a).norm(), 1e-9 * H_a.norm());
  EXPECT_LT((g_t - g_a).norm(), 1e-9 * g_a.norm());
}

}  // namespace
}  // namespace vti::photometric
