// Timing figures for the window's photometric residuals (printed, never asserted): a window of
// K keyframes with P points each at 640x512, every point observed in every other keyframe, as
// the sliding window builds it. Prints, per residual block:
//   cost_only   PhotometricCost::Evaluate without Jacobians
//   cost_jac    with Jacobians (our analytic code alone)
//   ceres_jac   Problem::Evaluate with the Jacobian (adds Ceres' per-block overhead and the
//               manifold products)
// and, from the same perturbed start, one Ceres DENSE_SCHUR solve with Ceres' time breakdown and
// one solve of the window's own Schur-complement LM (backend/schur_lm) with 1 and 2 threads, so
// the ratio comes from one run on one machine, then the best of `reps` one-thread solves.
// Usage: bench_photometric [points_per_keyframe=150] [keyframes=8] [reps=5]
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "core/common/allocator.hpp"
#include "core/backend/parameter_blocks.hpp"
#include "core/backend/schur_lm.hpp"
#include "core/photometric/image_pyramid.hpp"
#include "core/photometric/photometric_cost.hpp"
#include "core/photometric/pixel_selector.hpp"
#include "synthetic_images.hpp"

namespace {
using namespace vti;
using namespace vti::photometric;
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Window {
  CameraModel K;
  std::vector<GradientImage> images;
  std::vector<cv::Mat> grey;  ///< the images' intensities, which the costs read
  std::vector<backend::PoseBlock> poses;
  std::vector<std::array<double, 2>> affine;
  struct Point {
    int host;
    HostPatch patch;
    double rho;
  };
  std::vector<Point> points;
  std::vector<std::unique_ptr<PhotometricCost>> costs;
  std::vector<std::array<int, 2>> pairs;  ///< point, target of each cost
  cv::Mat first_image;                     ///< keyframe 0's image (CV_32F)
};

Window make_window(int P, int K) {
  Window w;
  w.K.width = 640;
  w.K.height = 512;
  w.K.fx = w.K.fy = 458;
  w.K.cx = 319.5;
  w.K.cy = 255.5;
  // A fronto-parallel textured plane 6 m ahead seen from keyframes 0.15 m apart: the target
  // images are rendered consistently from it, so residuals are near zero at the truth.
  const double depth = 6.0, step = 0.15;
  std::vector<SE3> T_w_c;
  for (int k = 0; k < K; ++k) T_w_c.emplace_back(so3::exp(Vec3(0.0, 0.002 * k, 0.0)), Vec3(step * k, 0.0, 0.0));
  for (int k = 0; k < K; ++k) {
    cv::Mat img(w.K.height, w.K.width, CV_32FC1);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const Vec3 ray((x - w.K.cx) / w.K.fx, (y - w.K.cy) / w.K.fy, 1.0);
        const Vec3 d = T_w_c[k].rotation() * ray;
        const Vec3 o = T_w_c[k].translation();
        const double s = (depth - o.z()) / d.z();
        const Vec3 X = o + s * d;
        img.at<float>(y, x) = static_cast<float>(test::texture_value(200 * X.x(), 200 * X.y(), 3));
      }
    if (k == 0) w.first_image = img;
    w.images.push_back(make_gradient_image(img));
    w.grey.push_back(img);
    w.poses.push_back(backend::se3_to_block(T_w_c[k]));
    w.affine.push_back({0.0, 0.0});
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(8, w.K.width - 9), uy(8, w.K.height - 9);
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < P; ++i) {
      const Vec2 uv(ux(rng), uy(rng));
      const Vec3 ray((uv.x() - w.K.cx) / w.K.fx, (uv.y() - w.K.cy) / w.K.fy, 1.0);
      const Vec3 d = T_w_c[k].rotation() * ray;
      const double s = (depth - T_w_c[k].translation().z()) / d.z();
      w.points.push_back({k, make_host_patch(w.images[k], uv, 50.0), 1.0 / s});
    }
  PhotometricResidualSettings settings;
  // In the window's order: host by host, each host's points target by target.
  for (int h = 0; h < K; ++h)
    for (int t = 0; t < K; ++t) {
      if (t == h) continue;
      for (size_t p = 0; p < w.points.size(); ++p) {
        if (w.points[p].host != h) continue;
        w.costs.emplace_back(new PhotometricCost(w.points[p].patch, w.K, w.K, IntensityImage::of(w.grey[t]), SE3(), SE3(), settings));
        w.pairs.push_back({static_cast<int>(p), t});
      }
    }
  return w;
}

double time_direct(const Window& w, bool jac, int reps) {
  double res[8], jp0[56], jp1[56], jr[8], ja0[16], ja1[16];
  double* J[5] = {jp0, jp1, jr, ja0, ja1};
  double sink = 0;
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r)
    for (size_t i = 0; i < w.costs.size(); ++i) {
      const auto& pt = w.points[w.pairs[i][0]];
      const int t = w.pairs[i][1];
      const double* P[5] = {w.poses[pt.host].data(), w.poses[t].data(), &pt.rho, w.affine[pt.host].data(),
                            w.affine[t].data()};
      w.costs[i]->Evaluate(P, res, jac ? J : nullptr);
      sink += res[0];
    }
  const double ms = ms_since(t0);
  if (sink == 12345.678) std::printf(" ");
  return 1e6 * ms / (reps * static_cast<double>(w.costs.size()));  // ns per block
}

}  // namespace

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();  // as in vti: the figures are the program's
  const int P = argc > 1 ? std::atoi(argv[1]) : 150;
  const int K = argc > 2 ? std::atoi(argv[2]) : 8;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 5;
  Window w = make_window(P, K);
  std::printf("window: %d keyframes x %d points, %zu photometric residual blocks (640x512)\n", K, P, w.costs.size());
  std::printf("cost_only  %7.0f ns/block\n", time_direct(w, false, reps));
  std::printf("cost_jac   %7.0f ns/block\n", time_direct(w, true, reps));
  {
    // A new keyframe's pixel selection (part of window_new_points) with the default options; the
    // best of several runs, which the machine's noise disturbs least.
    const auto pyr = ImagePyramid::build(w.first_image);
    const PixelSelectorOptions so;
    double best = 1e30;
    size_t n = 0;
    for (int r = 0; r < 15; ++r) {
      const auto t0 = Clock::now();
      n = select_pixels(pyr, so, 8).size();
      best = std::min(best, ms_since(t0));
    }
    std::printf("select     %7.2f ms per 640x512 frame (%zu pixels, best of 15)\n", best, n);
  }

  backend::PoseManifold manifold;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.disable_all_safety_checks = true;
  ceres::Problem problem(po);
  for (int k = 0; k < K; ++k) {
    problem.AddParameterBlock(w.poses[k].data(), 7, &manifold);
    problem.AddParameterBlock(w.affine[k].data(), 2);
  }
  problem.SetParameterBlockConstant(w.poses[0].data());
  for (size_t i = 0; i < w.costs.size(); ++i) {
    auto& pt = w.points[w.pairs[i][0]];
    const int t = w.pairs[i][1];
    problem.AddResidualBlock(w.costs[i].get(), nullptr,
                             {w.poses[pt.host].data(), w.poses[t].data(), &pt.rho, w.affine[pt.host].data(),
                              w.affine[t].data()});
  }
  {
    ceres::CRSMatrix J;
    double cost = 0;
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &J);
    std::printf("ceres_jac  %7.0f ns/block (Problem::Evaluate into a CRS matrix)\n",
                1e6 * ms_since(t0) / (reps * static_cast<double>(w.costs.size())));
  }
  // Perturb every pose but the gauge and every depth, then solve as the window does.
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (int k = 1; k < K; ++k) {
    Vec6 d;
    for (int j = 0; j < 6; ++j) d[j] = (j < 3 ? 0.01 : 0.002) * n01(rng);
    w.poses[k] = backend::pose_plus(w.poses[k], d);
  }
  for (auto& p : w.points) p.rho *= 1.0 + 0.05 * n01(rng);
  const auto start_poses = w.poses;
  std::vector<double> start_rho;
  for (const auto& p : w.points) start_rho.push_back(p.rho);
  const auto affine0 = w.affine;
  auto reset = [&] {
    w.poses = start_poses;
    w.affine = affine0;
    for (size_t i = 0; i < w.points.size(); ++i) w.points[i].rho = start_rho[i];
  };
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = 6;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  const auto t0 = Clock::now();
  ceres::Solve(so, &problem, &sum);
  const double ceres_ms = ms_since(t0);
  std::printf("solve      %7.1f ms: %d iterations, preprocess %.1f, jacobians %.1f (%d), residuals %.1f (%d), linear %.1f ms\n",
              ceres_ms, static_cast<int>(sum.iterations.size()), 1e3 * sum.preprocessor_time_in_seconds,
              1e3 * sum.jacobian_evaluation_time_in_seconds, sum.num_jacobian_evaluations,
              1e3 * sum.residual_evaluation_time_in_seconds, sum.num_residual_evaluations,
              1e3 * sum.linear_solver_time_in_seconds);
  const double ceres_cost = sum.final_cost;
  for (int threads : {1, 2, 0}) {
    // 0: one thread again, solved `reps` times from the same start and the best time kept (the
    // figure to compare builds by on a noisy machine).
    const int runs = threads == 0 ? std::max(1, reps) : 1;
    double best_ms = 1e30;
    backend::SchurLmSummary s2;
    for (int run = 0; run < runs; ++run) {
      reset();
      backend::SchurLmProblem own;
      for (int k = 0; k < K; ++k) {
        own.add_frame_block(w.poses[k].data(), 7, &manifold);
        own.add_frame_block(w.affine[k].data(), 2);
      }
      own.set_constant(w.poses[0].data());
      for (auto& pt : w.points) own.add_point_block(&pt.rho, 1e-4);
      for (size_t i = 0; i < w.costs.size(); ++i) {
        auto& pt = w.points[w.pairs[i][0]];
        const int t = w.pairs[i][1];
        own.add_residual(w.costs[i].get(), nullptr,
                         {w.poses[pt.host].data(), w.poses[t].data(), &pt.rho, w.affine[pt.host].data(), w.affine[t].data()});
      }
      backend::SchurLmOptions o;
      o.max_iterations = 6;
      o.function_tolerance = so.function_tolerance;
      o.threads = std::max(1, threads);
      const auto t1 = Clock::now();
      s2 = own.solve(o);
      best_ms = std::min(best_ms, ms_since(t1));
    }
    const double ms = best_ms;
    if (threads == 0) {
      std::printf("schur_lm   %7.1f ms (1 thread, best of %d)\n", ms, runs);
      continue;
    }
    std::printf("schur_lm   %7.1f ms (%d thread%s, %.2fx Ceres): %d iterations, jacobians %.1f, linear %.1f ms; final cost %.6g (Ceres %.6g)\n",
                ms, threads, threads > 1 ? "s" : "", ceres_ms / ms, s2.iterations, 1e3 * s2.jacobian_time_s,
                1e3 * s2.linear_time_s, s2.final_cost, ceres_cost);
  }
  return 0;
}
