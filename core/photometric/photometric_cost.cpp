#include "core/photometric/photometric_cost.hpp"

#include "core/photometric/affine.hpp"

#include <cstring>

#include "core/backend/parameter_blocks.hpp"

namespace vti::photometric {

HostPatch make_host_patch(const GradientImage& host, const Vec2& uv, double gradient_c) {
  HostPatch p;
  p.uv = uv;
  for (int k = 0; k < kPatternSize; ++k) {
    const double x = uv.x() + kPattern[k][0], y = uv.y() + kPattern[k][1];
    const Eigen::Vector3d v = host.inside(x, y, 0.0) ? interpolate(host, x, y) : Eigen::Vector3d::Zero();
    p.intensity[k] = v[0];
    // The square root once here, not in every Ceres evaluation.
    p.sqrt_weight[k] = std::sqrt(gradient_weight(v[1] * v[1] + v[2] * v[2], gradient_c));
  }
  return p;
}

namespace {
// evaluate_pattern with the host-to-target camera transform as (R, t): the window's cost keeps
// them between residuals of one pose pair (RelativePoseCache below).
template <class Image>
int evaluate_pattern_rt(const HostPatch& patch, const CameraModel& Kh, const CameraModel& Kt, const Image& target,
                        const Mat3& R, const Vec3& t, double rho, const double* ab_host, const double* ab_target,
                        const PhotometricResidualSettings& s, double* res, PatternJacobian3* J_p, double* J_rho,
                        PatternJacobian2* J_abh, PatternJacobian2* J_abt, const PatchPrefetcher* centre,
                        PatternJacobian3* p_ct) {
  auto zero_row = [&](int k) {
    res[k] = 0;
    if (J_p) J_p->row(k).setZero();
    if (J_rho) J_rho[k] = 0;
    if (J_abh) J_abh->row(k).setZero();
    if (J_abt) J_abt->row(k).setZero();
    if (p_ct) p_ct->row(k).setZero();
  };
  if (!(rho > 1e-9)) {
    for (int k = 0; k < kPatternSize; ++k) zero_row(k);
    return 0;
  }
  const AffineRelative aff = relative_affine(ab_host, ab_target, s.exposure_ratio);
  // The pattern's rays differ from the centre's by fixed steps along the host image axes, so the
  // rotated ray of pixel k is R ray_c + dx_k R e_x / fx + dy_k R e_y / fy: one division per
  // residual instead of three per pixel.
  const double inv_rho = 1.0 / rho;
  const Vec3 R_ray_c = R * Vec3((patch.uv.x() - Kh.cx) / Kh.fx, (patch.uv.y() - Kh.cy) / Kh.fy, 1.0);
  const Vec3 R_step_x = R.col(0) / Kh.fx, R_step_y = R.col(1) / Kh.fy;
  int inside = 0;
  for (int k = 0; k < kPatternSize; ++k) {
    const Vec3 R_ray = R_ray_c + kPattern[k][0] * R_step_x + kPattern[k][1] * R_step_y;
    const Vec3 p = R_ray * inv_rho + t;
    if (p.z() < 1e-6) {
      zero_row(k);
      continue;
    }
    const double iz = 1.0 / p.z();
    const double u = Kt.fx * p.x() * iz + Kt.cx, v = Kt.fy * p.y() * iz + Kt.cy;
    if (centre && kPattern[k][0] == 0 && kPattern[k][1] == 0) centre->record(u, v);
    if (!target.inside(u, v, s.border)) {
      zero_row(k);
      continue;
    }
    const Eigen::Vector3d It = interpolate(target, u, v, s.exact_gradient);
    if (s.saturation > 0 && (It[0] >= s.saturation || patch.intensity[k] >= s.saturation)) {
      zero_row(k);
      continue;
    }
    ++inside;
    if (p_ct) p_ct->row(k) = p.transpose();
    const double raw = It[0] - (aff.a * patch.intensity[k] + aff.b);
    const double sw = patch.sqrt_weight[k];
    double dh = 1;
    res[k] = huber_residual(sw * raw, s.huber, &dh);
    const double f = sw * dh;  // d res / d raw
    if (J_p || J_rho) {
      // d raw / d p = grad I_t * d pi / d p.
      const double gx = f * It[1] * Kt.fx * iz, gy = f * It[2] * Kt.fy * iz;
      const double gz = -(gx * p.x() + gy * p.y()) * iz;
      if (J_p) J_p->row(k) << gx, gy, gz;
      if (J_rho) J_rho[k] = -(gx * R_ray.x() + gy * R_ray.y() + gz * R_ray.z()) * inv_rho * inv_rho;
    }
    // raw = I_t - a I_h - b_t + a b_h with a = exp(a_t - a_h) e.
    const double dA = aff.a * (patch.intensity[k] - ab_host[1]);
    if (J_abh) {
      (*J_abh)(k, 0) = f * dA;
      (*J_abh)(k, 1) = f * aff.a;
    }
    if (J_abt) {
      (*J_abt)(k, 0) = -f * dA;
      (*J_abt)(k, 1) = -f;
    }
  }
  return inside;
}
}  // namespace

template <class Image>
int evaluate_pattern(const HostPatch& patch, const CameraModel& Kh, const CameraModel& Kt, const Image& target,
                     const SE3& T_ct_ch, double rho, const double* ab_host, const double* ab_target,
                     const PhotometricResidualSettings& s, double* res, PatternJacobian3* J_p, double* J_rho,
                     PatternJacobian2* J_abh, PatternJacobian2* J_abt, const PatchPrefetcher* centre,
                     PatternJacobian3* p_ct) {
  return evaluate_pattern_rt(patch, Kh, Kt, target, T_ct_ch.rotation(), T_ct_ch.translation(), rho, ab_host,
                             ab_target, s, res, J_p, J_rho, J_abh, J_abt, centre, p_ct);
}
template int evaluate_pattern<GradientImage>(const HostPatch&, const CameraModel&, const CameraModel&,
                                             const GradientImage&, const SE3&, double, const double*, const double*,
                                             const PhotometricResidualSettings&, double*, PatternJacobian3*, double*,
                                             PatternJacobian2*, PatternJacobian2*, const PatchPrefetcher*,
                                             PatternJacobian3*);
template int evaluate_pattern<IntensityImage>(const HostPatch&, const CameraModel&, const CameraModel&,
                                              const IntensityImage&, const SE3&, double, const double*, const double*,
                                              const PhotometricResidualSettings&, double*, PatternJacobian3*, double*,
                                              PatternJacobian2*, PatternJacobian2*, const PatchPrefetcher*,
                                              PatternJacobian3*);

void lift_pose_jacobian_rows(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>>& Jt,
                             const double* pose, double* out) {
  const Eigen::Map<const Quat> q(pose + 3);
  const Mat3 R = q.normalized().toRotationMatrix();
  // d q / d w for q * Exp(w) at 0: 0.5 * q (x) [w, 0]; its 4x3 block M has orthogonal columns of
  // norm 0.5, so the left inverse is 4 M^T.
  Eigen::Matrix<double, 4, 3> M;  // rows: x, y, z, w of the quaternion
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  M << w, -z, y,
       z, w, -x,
      -y, x, w,
      -x, -y, -z;
  M *= 0.5;
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> J(out, Jt.rows(), 7);
  J.leftCols<3>() = Jt.leftCols<3>() * R.transpose();
  J.rightCols<4>() = Jt.rightCols<3>() * (4.0 * M.transpose());
}

namespace {
SE3 pose_from(const double* p) {
  return SE3(Eigen::Map<const Quat>(p + 3), Eigen::Map<const Vec3>(p));
}
}  // namespace

std::shared_ptr<const PhotometricCameraPair> PhotometricCameraPair::make(const CameraModel& K_host,
                                                                         const CameraModel& K_target, const SE3& T_b_ch,
                                                                         const SE3& T_b_ct,
                                                                         const PhotometricResidualSettings& settings) {
  return std::make_shared<const PhotometricCameraPair>(
      PhotometricCameraPair{K_host, K_target, T_b_ch, T_b_ct.inverse(), settings});
}

PhotometricCost::PhotometricCost(const HostPatch& patch, const CameraModel& K_host, const CameraModel& K_target,
                                 const IntensityImage& target, const SE3& T_b_ch, const SE3& T_b_ct,
                                 const PhotometricResidualSettings& settings)
    : PhotometricCost(patch, PhotometricCameraPair::make(K_host, K_target, T_b_ch, T_b_ct, settings), target) {}

PhotometricCost::PhotometricCost(const HostPatch& patch, std::shared_ptr<const PhotometricCameraPair> cameras,
                                 const IntensityImage& target)
    : patch_(patch), cams_(std::move(cameras)), target_(target) {}

bool PhotometricCost::Evaluate(double const* const* P, double* residuals, double** jac) const {
  return evaluate(P, residuals, jac, false);
}

bool PhotometricCost::EvaluateTangent(double const* const* P, double* residuals, double** jac) const {
  return evaluate(P, residuals, jac, true);
}

void PatchPrefetcher::prefetch(const IntensityImage& im) const {
  const int cu = static_cast<int>(u_), cv = static_cast<int>(v_);
  // Rows and columns the pattern (radius 2), its bilinear neighbours and their central
  // differences touch: 8 floats (32 bytes) in each of 8 rows.
  constexpr int r = kPatternRadius + 1;
  if (cu < r || cv < r || cu + r + 1 >= im.w || cv + r + 1 >= im.h) return;
  for (int y = cv - r; y <= cv + r + 1; ++y) {
    const float* row = im.data + static_cast<size_t>(y) * im.w;
    __builtin_prefetch(row + cu - r);
    __builtin_prefetch(row + cu + r + 1);
  }
}

namespace {
// The camera transforms of the last pose pair and extrinsics this thread evaluated. The window
// adds a host's residuals target by target, so consecutive evaluations mostly share them; the
// key is every input they are computed from (compared as bytes: a spurious difference only
// recomputes), so a hit gives the same values bit for bit.
struct RelativePoseCache {
  double host[backend::kPoseSize] = {}, target[backend::kPoseSize] = {};
  SE3 T_ct_b, T_b_ch;
  Mat3 R_ct_ch, R_ct_bh, R_ct_b;
  Vec3 t_ct_ch, t_ct_bh;
  bool valid = false;
};
thread_local RelativePoseCache t_relative_pose;

const RelativePoseCache& relative_pose(const double* host, const double* target, const PhotometricCameraPair& c) {
  RelativePoseCache& rc = t_relative_pose;
  constexpr size_t kPoseBytes = sizeof(double) * backend::kPoseSize;
  if (rc.valid && std::memcmp(rc.host, host, kPoseBytes) == 0 && std::memcmp(rc.target, target, kPoseBytes) == 0 &&
      std::memcmp(&rc.T_ct_b, &c.T_ct_b, sizeof(SE3)) == 0 && std::memcmp(&rc.T_b_ch, &c.T_b_ch, sizeof(SE3)) == 0)
    return rc;
  const SE3 T_w_bh = pose_from(host), T_w_bt = pose_from(target);
  const SE3 T_bt_bh = T_w_bt.inverse() * T_w_bh;
  const SE3 T_ct_bh = c.T_ct_b * T_bt_bh;
  const SE3 T_ct_ch = T_ct_bh * c.T_b_ch;
  std::memcpy(rc.host, host, kPoseBytes);
  std::memcpy(rc.target, target, kPoseBytes);
  rc.T_ct_b = c.T_ct_b;
  rc.T_b_ch = c.T_b_ch;
  rc.R_ct_ch = T_ct_ch.rotation();
  rc.t_ct_ch = T_ct_ch.translation();
  rc.R_ct_bh = T_ct_bh.rotation();
  rc.t_ct_bh = T_ct_bh.translation();
  rc.R_ct_b = c.T_ct_b.rotation();
  rc.valid = true;
  return rc;
}
}  // namespace

bool PhotometricCost::evaluate(double const* const* P, double* residuals, double** jac, bool tangent) const {
  const PhotometricCameraPair& c = *cams_;
  const RelativePoseCache& rp = relative_pose(P[0], P[1], c);
  const double rho = P[2][0];
  using J83 = Eigen::Matrix<double, 8, 3, Eigen::RowMajor>;
  J83 J_p, p_ct;
  Eigen::Matrix<double, 8, 2, Eigen::RowMajor> J_abh, J_abt;
  double J_rho[8];
  const bool want_pose = jac && (jac[0] || jac[1]);
  evaluate_pattern_rt(patch_, c.K_host, c.K_target, target_, rp.R_ct_ch, rp.t_ct_ch, rho, P[3], P[4], c.settings,
                      residuals, want_pose ? &J_p : nullptr, jac && jac[2] ? J_rho : nullptr,
                      jac && jac[3] ? &J_abh : nullptr, jac && jac[4] ? &J_abt : nullptr, &prefetcher_,
                      want_pose ? &p_ct : nullptr);
  if (!jac) return true;
  if (want_pose) {
    // Per pixel k, with g = d r_k / d p (row) and p the point in the target camera:
    //   host   T_w_bh Exp(d):  dp/dv = R_ct_bh,  dp/dw = -R_ct_bh hat(X_bh)
    //   target T_w_bt Exp(d):  dp/dv = -R_ct_b,  dp/dw =  R_ct_b hat(X_bt)
    // Since R_ct_bh X_bh = p - t_ct_bh and R_ct_b X_bt = p - t_ct_b, the rotation rows are
    // ((p - t_ct_bh) x g) R_ct_bh and -((p - t_ct_b) x g) R_ct_b: everything comes from p and g,
    // and the 8 rows go through each rotation as one 8x3 product. Dropped pixels have g = 0.
    J83 C_h, C_t;
    const Vec3& t_h = rp.t_ct_bh;
    const Vec3& t_t = c.T_ct_b.translation();
    for (int k = 0; k < kPatternSize; ++k) {
      const Vec3 g = J_p.row(k).transpose(), p = p_ct.row(k).transpose();
      if (jac[0]) C_h.row(k) = (p - t_h).cross(g).transpose();
      if (jac[1]) C_t.row(k) = (p - t_t).cross(g).transpose();
    }
    const Mat3& R_ct_bh = rp.R_ct_bh;
    const Mat3& R_ct_b = rp.R_ct_b;
    using J86 = Eigen::Matrix<double, 8, 6, Eigen::RowMajor>;
    J86 Jh_local, Jt_local;
    // Tangent: straight into the caller's buffers.
    Eigen::Map<J86> Jh(tangent && jac[0] ? jac[0] : Jh_local.data()), Jt(tangent && jac[1] ? jac[1] : Jt_local.data());
    if (jac[0]) {
      Jh.leftCols<3>().noalias() = J_p * R_ct_bh;
      Jh.rightCols<3>().noalias() = C_h * R_ct_bh;
    }
    if (jac[1]) {
      Jt.leftCols<3>().noalias() = -J_p * R_ct_b;
      Jt.rightCols<3>().noalias() = -C_t * R_ct_b;
    }
    if (!tangent && jac[0]) lift_pose_jacobian_rows(Jh, P[0], jac[0]);
    if (!tangent && jac[1]) lift_pose_jacobian_rows(Jt, P[1], jac[1]);
  }
  if (jac[2]) std::copy(J_rho, J_rho + 8, jac[2]);
  if (jac[3]) Eigen::Map<Eigen::Matrix<double, 8, 2, Eigen::RowMajor>>{jac[3]} = J_abh;
  if (jac[4]) Eigen::Map<Eigen::Matrix<double, 8, 2, Eigen::RowMajor>>{jac[4]} = J_abt;
  return true;
}

void PhotometricCost::RelativePoseMap(const double* pose_host, const double* pose_target, double* M) const {
  // T_w_bt Exp(d) changes T_bt_bh to Exp(-d) T_bt_bh = T_bt_bh Exp(-Adj(T_bh_bt) d) (first order).
  const Mat6 A = -(pose_from(pose_host).inverse() * pose_from(pose_target)).adjoint();
  Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>{M} = A;
}

StaticStereoCost::StaticStereoCost(const HostPatch& patch, const CameraModel& K_host, const CameraModel& K_target,
                                   const IntensityImage& target, const SE3& T_ct_ch,
                                   const PhotometricResidualSettings& settings)
    : StaticStereoCost(patch, std::make_shared<const StereoCameraPair>(StereoCameraPair{K_host, K_target, T_ct_ch, settings}),
                       target) {}

StaticStereoCost::StaticStereoCost(const HostPatch& patch, std::shared_ptr<const StereoCameraPair> cameras,
                                   const IntensityImage& target)
    : patch_(patch), cams_(std::move(cameras)), target_(target) {}

bool StaticStereoCost::Evaluate(double const* const* P, double* residuals, double** jac) const {
  Eigen::Matrix<double, 8, 2, Eigen::RowMajor> J_abh, J_abt;
  double J_rho[8];
  const StereoCameraPair& c = *cams_;
  evaluate_pattern(patch_, c.K_host, c.K_target, target_, c.T_ct_ch, P[0][0], P[1], P[2], c.settings, residuals, nullptr,
                   jac && jac[0] ? J_rho : nullptr, jac && jac[1] ? &J_abh : nullptr, jac && jac[2] ? &J_abt : nullptr,
                   &prefetcher_);
  if (!jac) return true;
  if (jac[0]) std::copy(J_rho, J_rho + 8, jac[0]);
  if (jac[1]) Eigen::Map<Eigen::Matrix<double, 8, 2, Eigen::RowMajor>>{jac[1]} = J_abh;
  if (jac[2]) Eigen::Map<Eigen::Matrix<double, 8, 2, Eigen::RowMajor>>{jac[2]} = J_abt;
  return true;
}

}  // namespace vti::photometric
