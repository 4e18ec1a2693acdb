#include "core/imu/imu_initializer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <fmt/format.h>

#include "core/imu/gravity_alignment.hpp"

namespace vti::imu {

namespace {
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

/// Whitening for the [dv, dp] part of a preintegration's covariance (rows: v then p).
Eigen::Matrix<double, 6, 6> vp_sqrt_info(const Preintegration& p) {
  Eigen::Matrix<double, 6, 6> cov = p.covariance().bottomRightCorner<6, 6>();
  // Floor so that a nearly noise-free configuration stays well conditioned.
  cov += Eigen::Matrix<double, 6, 6>::Identity() * 1e-12;
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(cov);
  const Eigen::Matrix<double, 6, 6> L = llt.matrixL();
  return L.triangularView<Eigen::Lower>().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

/// Two unit vectors orthogonal to n (the gravity tangent basis).
Eigen::Matrix<double, 3, 2> tangent_basis(const Vec3& n) {
  Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  Vec3 b1 = (a - n * n.dot(a)).normalized();
  Vec3 b2 = n.cross(b1);
  Eigen::Matrix<double, 3, 2> B;
  B << b1, b2;
  return B;
}
}  // namespace

Vec3 estimate_gyro_bias(const std::vector<Mat3>& R_v_b, const std::vector<Preintegration>& preint, int iterations) {
  Vec3 bg = preint.empty() ? Vec3::Zero() : preint.front().bg_lin();
  for (int it = 0; it < iterations; ++it) {
    Mat3 H = Mat3::Zero();
    Vec3 g = Vec3::Zero();
    for (size_t k = 0; k < preint.size(); ++k) {
      const auto& p = preint[k];
      const Mat3 E = p.corrected_dR(bg).transpose() * R_v_b[k].transpose() * R_v_b[k + 1];
      const Vec3 r = so3::log(E);
      // Same derivative as the ImuFactor's rotation residual w.r.t. b_g.
      const Mat3 J = -so3::right_jacobian_inv(r) * E.transpose() *
                     so3::right_jacobian(p.J_R_bg() * (bg - p.bg_lin())) * p.J_R_bg();
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    const Vec3 delta = -H.ldlt().solve(g);
    bg += delta;
    if (delta.norm() < 1e-10) break;
  }
  return bg;
}

ImuInitResult initialize_imu(const std::vector<VisualKeyframe>& keyframes, const std::vector<Preintegration>& preint_in,
                             const SE3& T_b_c, const ImuInitializerOptions& opt) {
  ImuInitResult res;
  const int n = static_cast<int>(keyframes.size());
  if (n < opt.min_keyframes || static_cast<int>(preint_in.size()) != n - 1) {
    res.message = fmt::format("need >= {} keyframes and n-1 preintegrations (got {} and {})", opt.min_keyframes, n,
                              preint_in.size());
    return res;
  }
  const double G = preint_in.front().noise().gravity_magnitude;
  const Mat3 R_c_b = T_b_c.rotation().transpose();
  const Vec3 p_c_b = -(R_c_b * T_b_c.translation());  // body origin in the camera frame (metric)

  std::vector<Mat3> R_v_b(n);
  std::vector<Vec3> c(n), lever(n);  // unscaled camera position; metric lever arm R_v_c p_c_b
  for (int k = 0; k < n; ++k) {
    R_v_b[k] = keyframes[k].T_v_c.rotation() * R_c_b;
    c[k] = keyframes[k].T_v_c.translation();
    lever[k] = keyframes[k].T_v_c.rotation() * p_c_b;
  }

  // 1. Gyro bias from rotations, then re-integrate about it.
  std::vector<Preintegration> preint = preint_in;
  res.gyro_bias = estimate_gyro_bias(R_v_b, preint, opt.gyro_bias_iterations);
  for (auto& p : preint) p.repropagate(res.gyro_bias, p.ba_lin());
  const Vec3 ba_lin = preint.front().ba_lin();

  // 2./3. Linear system in x = [v_0..v_{n-1} (visual frame, metric), g-or-dg, s, (ba)].
  //   position: s (c_j - c_i) - v_i dt - 1/2 g dt^2 - R_i J_p_ba dba = R_i dp - (lever_j - lever_i)
  //   velocity: v_j - v_i - g dt - R_i J_v_ba dba                   = R_i dv
  // each pair rotated into body i and whitened by the preintegration covariance.
  Vec3 gravity_dir = Vec3::Zero();
  Vec3 dba = Vec3::Zero();
  double scale = 0;
  MatX H_final;
  int s_index = 0;
  double rms = 0;
  VecX x;
  for (int stage = 0; stage <= opt.refine_iterations; ++stage) {
    const bool refine = stage > 0;
    const int ng = refine ? 2 : 3;
    const int nb = refine ? 3 : 0;
    const int nx = 3 * n + ng + 1 + nb;
    const int gi = 3 * n, si = 3 * n + ng, bi = si + 1;
    const Eigen::Matrix<double, 3, 2> B = refine ? tangent_basis(gravity_dir) : Eigen::Matrix<double, 3, 2>::Zero();
    const Vec3 g0 = G * gravity_dir;  // gravity at the linearisation point (refinement only)
    MatX H = MatX::Zero(nx, nx);
    VecX rhs = VecX::Zero(nx);
    double sq = 0;
    int rows_total = 0;
    std::vector<std::pair<MatX, VecX>> blocks;
    for (int k = 0; k + 1 < n; ++k) {
      const auto& p = preint[k];
      const double dt = p.dt();
      const Mat3& Ri = R_v_b[k];
      MatX A = MatX::Zero(6, nx);
      Eigen::Matrix<double, 6, 1> b;
      // velocity rows
      A.block<3, 3>(0, 3 * (k + 1)) = Mat3::Identity();
      A.block<3, 3>(0, 3 * k) = -Mat3::Identity();
      // position rows
      A.block<3, 3>(3, 3 * k) = -Mat3::Identity() * dt;
      A.block<3, 1>(3, si) = c[k + 1] - c[k];
      b.head<3>() = Ri * p.dv();
      b.tail<3>() = Ri * p.dp() - (lever[k + 1] - lever[k]);
      if (!refine) {
        A.block<3, 3>(0, gi) = -Mat3::Identity() * dt;
        A.block<3, 3>(3, gi) = -0.5 * Mat3::Identity() * dt * dt;
      } else {
        // g = g0 + G B dg
        A.block<3, 2>(0, gi) = -G * B * dt;
        A.block<3, 2>(3, gi) = -0.5 * G * B * dt * dt;
        b.head<3>() += g0 * dt;
        b.tail<3>() += 0.5 * g0 * dt * dt;
        A.block<3, 3>(0, bi) = -Ri * p.J_v_ba();
        A.block<3, 3>(3, bi) = -Ri * p.J_p_ba();
      }
      // Rotate into body i and whiten: the covariance lives in body-i coordinates, order (v, p).
      Eigen::Matrix<double, 6, 6> Rt = Eigen::Matrix<double, 6, 6>::Zero();
      Rt.topLeftCorner<3, 3>() = Ri.transpose();
      Rt.bottomRightCorner<3, 3>() = Ri.transpose();
      const Eigen::Matrix<double, 6, 6> W = vp_sqrt_info(p) * Rt;
      const MatX Aw = W * A;
      const VecX bw = W * b;
      H += Aw.transpose() * Aw;
      rhs += Aw.transpose() * bw;
      blocks.emplace_back(Aw, bw);
      rows_total += 6;
    }
    if (refine) {
      // Weak zero-mean prior on the accel bias change (x holds the total change from ba_lin,
      // not an increment): the bias is poorly observable over a short initialisation window.
      const double w = 1.0 / (opt.accel_bias_prior_std * opt.accel_bias_prior_std);
      H.block<3, 3>(bi, bi) += w * Mat3::Identity();
    }
    Eigen::LDLT<MatX> ldlt(H);
    x = ldlt.solve(rhs);
    if (!x.allFinite()) {
      res.message = "linear system is singular (no motion?)";
      return res;
    }
    for (const auto& [Aw, bw] : blocks) sq += (Aw * x - bw).squaredNorm();
    rms = std::sqrt(sq / std::max(rows_total, 1));
    scale = x[si];
    if (!refine) {
      const Vec3 g = x.segment<3>(gi);
      if (g.norm() < 1e-6) {
        res.message = "gravity estimate vanished";
        return res;
      }
      gravity_dir = g.normalized();
    } else {
      gravity_dir = (gravity_dir + B * x.segment<2>(gi)).normalized();
      dba = x.segment<3>(bi);
    }
    H_final = H;
    s_index = si;
  }
  const MatX cov = H_final.ldlt().solve(MatX::Identity(H_final.rows(), H_final.cols()));
  res.scale = scale;
  res.scale_std = std::sqrt(std::max(cov(s_index, s_index), 0.0));
  res.gravity_v = G * gravity_dir;
  res.accel_bias = ba_lin + dba;
  res.rms_residual = rms;
  res.R_w_v = rotation_aligning_to_z(-gravity_dir);
  for (int k = 0; k < n; ++k) {
    const Vec3 v_v = x.segment<3>(3 * k);
    res.velocities_w.push_back(res.R_w_v * v_v);
    const Vec3 p_v = scale * c[k] + lever[k];
    res.T_w_b.emplace_back(Mat3(res.R_w_v * R_v_b[k]), Vec3(res.R_w_v * p_v));
  }

  const double rel = scale > 0 ? res.scale_std / scale : 1e9;
  if (!std::isfinite(scale) || !std::isfinite(res.scale_std)) {
    res.message = "scale is unobservable (singular system)";
  } else if (scale <= 0) {
    res.message = fmt::format("non-positive scale {:.4g}", scale);
  } else if (!(rel <= opt.max_relative_scale_std)) {
    res.message = fmt::format("scale not constrained: sigma_s/s = {:.3g} > {:.3g}", rel, opt.max_relative_scale_std);
  } else if (!(rms <= opt.max_rms_residual)) {
    res.message = fmt::format("IMU and visual motion disagree: whitened rms {:.3g} > {:.3g}", rms, opt.max_rms_residual);
  } else if (res.gyro_bias.norm() > opt.max_gyro_bias) {
    res.message = fmt::format("implausible gyro bias {:.3g} rad/s", res.gyro_bias.norm());
  } else if (res.accel_bias.norm() > opt.max_accel_bias) {
    res.message = fmt::format("implausible accel bias {:.3g} m/s^2", res.accel_bias.norm());
  } else {
    res.success = true;
    res.message = fmt::format("scale {:.5g} (sigma {:.2g}), |bg| {:.3g}, |ba| {:.3g}, rms {:.3g}", scale,
                              res.scale_std, res.gyro_bias.norm(), res.accel_bias.norm(), rms);
  }
  return res;
}

SE3 metric_body_pose(const SE3& T_v_b, const SE3& T_b_c, const Mat3& R_w_v, double scale) {
  const SE3 T_v_c = T_v_b * T_b_c;
  const SE3 T_w_c(Mat3(R_w_v * T_v_c.rotation()), Vec3(R_w_v * (scale * T_v_c.translation())));
  return T_w_c * T_b_c.inverse();
}

}  // namespace vti::imu
