#include "eval/calib/adjust.hpp"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "core/common/error.hpp"
#include "eval/calib/bias.hpp"
#include "eval/calib/projection.hpp"

namespace vti::calib {

namespace {

ceres::Solver::Options solver_options(const CalibOptions& o) {
  ceres::Solver::Options s;
  s.linear_solver_type = ceres::SPARSE_SCHUR;
  s.max_num_iterations = o.max_iterations;
  s.num_threads = 1;
  s.function_tolerance = 1e-12;
  s.parameter_tolerance = 1e-12;
  s.gradient_tolerance = 1e-14;
  return s;
}

double rms_of(const std::vector<Vec2>& r) {
  double ss = 0;
  for (const auto& e : r) ss += e.squaredNorm();
  return r.empty() ? 0.0 : std::sqrt(ss / r.size());
}

}  // namespace

std::vector<Vec2> view_residuals(const CameraData& cam, const View& v, const SE3& T_ref_board,
                                 const io::CircleGridTarget& t) {
  const SE3 T_c_board = cam.T_c_ref * T_ref_board;
  std::vector<Vec2> out;
  for (int i = 0; i < t.size(); ++i) {
    Vec2 uv;
    if (!cam.estimate.project(T_c_board * t.point(i), &uv)) uv = Vec2(1e6, 1e6);
    out.push_back(uv - v.obs[i]);
  }
  return out;
}

namespace {

// OpenCV's planar (Zhang) calibration: pinhole + k1 k2 p1 p2 into cam.estimate (the radtan
// coefficients only for a radtan camera; an equidistant one starts undistorted), and the
// per-view board poses (angle-axis, translation).
std::vector<std::array<double, 6>> opencv_start(CameraData& cam, const io::CircleGridTarget& t) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const auto& v : cam.views) {
    if (!v.used) continue;
    object.emplace_back(), image.emplace_back();
    for (int i = 0; i < t.size(); ++i) {
      const Vec3 X = t.point(i);
      object.back().emplace_back(static_cast<float>(X.x()), static_cast<float>(X.y()), 0.f);
      image.back().emplace_back(static_cast<float>(v.obs[i].x()), static_cast<float>(v.obs[i].y()));
    }
  }
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::calibrateCamera(object, image, cv::Size(cam.estimate.width, cam.estimate.height), K, dist, rvecs, tvecs,
                      cv::CALIB_FIX_K3);
  cam.estimate.fx = K.at<double>(0, 0), cam.estimate.fy = K.at<double>(1, 1);
  cam.estimate.cx = K.at<double>(0, 2), cam.estimate.cy = K.at<double>(1, 2);
  cam.estimate.distortion = cam.model;
  cam.estimate.coeffs = {0, 0, 0, 0};
  if (cam.model == Distortion::kRadtan)
    for (int i = 0; i < 4; ++i) cam.estimate.coeffs[i] = dist.at<double>(i);
  std::vector<std::array<double, 6>> poses(rvecs.size());
  for (size_t n = 0; n < rvecs.size(); ++n)
    for (int j = 0; j < 3; ++j) poses[n][j] = rvecs[n].at<double>(j), poses[n][3 + j] = tvecs[n].at<double>(j);
  return poses;
}

}  // namespace

void calibrate_camera(CameraData& cam, const io::CircleGridTarget& t, const CalibOptions& o) {
  std::vector<std::array<double, 6>> poses = opencv_start(cam, t);
  // The chosen model, refined over the same views.
  std::array<double, kIntrinsics> k;
  model_to_block(cam.estimate, k.data());
  ceres::Problem problem;
  size_t n = 0;
  for (auto& v : cam.views) {
    if (!v.used) continue;
    for (int i = 0; i < t.size(); ++i) {
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, kIntrinsics, 6>(
          new ReprojectionCost(cam.model, t.point(i), v.obs[i]));
      problem.AddResidualBlock(cost, new ceres::HuberLoss(o.huber_px), k.data(), poses[n].data());
    }
    ++n;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(o), &problem, &summary);
  cam.estimate = model_from_block(k.data(), cam.model, cam.estimate);
  n = 0;
  for (auto& v : cam.views) {
    if (!v.used) continue;
    v.T_c_board = pose_from_vector(poses[n++].data());
  }
}

BoardPoses init_rig(std::vector<CameraData>& cams) {
  BoardPoses boards;
  cams[0].T_c_ref = SE3();
  for (const auto& v : cams[0].views)
    if (v.used) boards[v.frame] = v.T_c_board;
  for (size_t i = 1; i < cams.size(); ++i) {
    // Mean of T_ci_board * T_ref_board^-1 over the shared views (quaternions sign-aligned).
    Eigen::Vector4d qsum = Eigen::Vector4d::Zero();
    Vec3 tsum = Vec3::Zero();
    int n = 0;
    Quat first;
    for (const auto& v : cams[i].views) {
      const auto it = boards.find(v.frame);
      if (!v.used || it == boards.end()) continue;
      const SE3 T = v.T_c_board * it->second.inverse();
      Quat q = T.so3();
      if (n == 0) first = q;
      if (q.dot(first) < 0) q.coeffs() = -q.coeffs();
      qsum += q.coeffs(), tsum += T.translation(), ++n;
    }
    require(n > 0, cams[i].label + ": no view shared with " + cams[0].label);
    Quat q;
    q.coeffs() = qsum.normalized();
    cams[i].T_c_ref = SE3(q, tsum / n);
  }
  // Frames the reference camera missed: their board pose from another camera.
  for (size_t i = 1; i < cams.size(); ++i)
    for (const auto& v : cams[i].views)
      if (v.used && !boards.count(v.frame)) boards[v.frame] = cams[i].T_c_ref.inverse() * v.T_c_board;
  return boards;
}

std::string solve_joint(std::vector<CameraData>& cams, BoardPoses& boards, const io::CircleGridTarget& t,
                        const CalibOptions& o) {
  std::vector<std::array<double, kIntrinsics>> k(cams.size());
  std::vector<std::array<double, 6>> extr(cams.size());
  std::map<int, std::array<double, 6>> board;
  for (size_t c = 0; c < cams.size(); ++c) {
    model_to_block(cams[c].estimate, k[c].data());
    pose_to_vector(cams[c].T_c_ref, extr[c].data());
  }
  for (const auto& [f, T] : boards) pose_to_vector(T, board[f].data());
  ceres::Problem problem;
  for (size_t c = 0; c < cams.size(); ++c)
    for (const auto& v : cams[c].views) {
      if (!v.used) continue;
      double* b = board.at(v.frame).data();
      for (int i = 0; i < t.size(); ++i) {
        auto* f = new ReprojectionCost(cams[c].model, t.point(i), v.obs[i]);
        auto* loss = new ceres::HuberLoss(o.huber_px);
        if (c == 0)
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, kIntrinsics, 6>(f), loss,
                                   k[c].data(), b);
        else
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, kIntrinsics, 6, 6>(f), loss,
                                   k[c].data(), b, extr[c].data());
      }
    }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(o), &problem, &summary);
  for (size_t c = 0; c < cams.size(); ++c) {
    cams[c].estimate = model_from_block(k[c].data(), cams[c].model, cams[c].estimate);
    if (c > 0) cams[c].T_c_ref = pose_from_vector(extr[c].data());
  }
  for (auto& [f, T] : boards)
    if (board.count(f)) T = pose_from_vector(board.at(f).data());
  for (auto& cam : cams) {
    double ss = 0;
    int n = 0;
    for (auto& v : cam.views) {
      const auto it = boards.find(v.frame);
      if (it == boards.end()) continue;  // a dropped view no other camera saw
      const auto r = view_residuals(cam, v, it->second, t);
      v.rms_px = rms_of(r);
      if (!v.used) continue;
      for (const auto& e : r) ss += e.squaredNorm(), ++n;
    }
    cam.rms_px = n ? std::sqrt(ss / n) : 0.0;
  }
  return fmt::format("{} iterations, cost {:.4g} -> {:.4g}", summary.iterations.size(), summary.initial_cost,
                     summary.final_cost);
}

int drop_outlier_views(std::vector<CameraData>& cams, const CalibOptions& o) {
  int dropped = 0;
  for (auto& cam : cams) {
    std::vector<double> rms;
    for (const auto& v : cam.views)
      if (v.used) rms.push_back(v.rms_px);
    if (rms.empty()) continue;
    std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
    const double median = rms[rms.size() / 2];
    const double limit = std::max(o.outlier_min_px, o.outlier_factor * median);
    for (auto& v : cam.views)
      if (v.used && v.rms_px > limit) {
        v.used = false;
        v.dropped = fmt::format("reprojection RMS {:.2f} px > {:.2f} px (max of {:.2f} px and {:.0f} x the median {:.3f} px)",
                                v.rms_px, limit, o.outlier_min_px, o.outlier_factor, median);
        ++dropped;
      }
  }
  return dropped;
}

void correct_bias(std::vector<CameraData>& cams, const BoardPoses& boards, const io::CircleGridTarget& t) {
  for (auto& cam : cams)
    for (auto& v : cam.views) {
      const auto it = boards.find(v.frame);
      if (it == boards.end()) continue;
      const std::vector<Vec2> bias = centre_bias(cam.estimate, cam.T_c_ref * it->second, t);
      for (int i = 0; i < t.size(); ++i) v.obs[i] = v.measured[i] - bias[i];
    }
}

}  // namespace vti::calib
