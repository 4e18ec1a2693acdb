#include "core/matching/triangulation.hpp"

#include <cmath>

namespace vti::matching {

MatchPoint triangulate_match(const Correspondence& c, const StereoRectifier& rect, const TriangulationOptions& opt) {
  MatchPoint p;
  p.uv_rgb = c.uv_rgb;
  p.uv_tir = c.uv_tir;
  p.score = c.score;
  p.tir_side = c.tir_side;
  p.grown = c.grown;
  Vec2 l, r;
  if (!rect.left_to_rect(c.uv_rgb, &l) || !rect.right_to_rect(c.uv_tir, &r)) {
    p.reason = RejectReason::kReprojection;  // a pixel that does not even undistort
    p.reprojection_error_px = INFINITY;
    return p;
  }
  const CameraModel& K = rect.rectified();
  p.epipolar_error_px = std::abs(l.y() - r.y());
  p.disparity_px = l.x() - r.x();

  // Midpoint in the rectified frame: the mean row splits the epipolar error between both views.
  const double d = p.disparity_px;
  const double v = 0.5 * (l.y() + r.y());
  const Vec3 ray_rect((l.x() - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
  const Vec3 ray_l = rect.R_rl_l().transpose() * ray_rect;  // z = 1 in rect -> cam0 frame
  if (d > 0 && ray_l.z() > 0) {
    const double k = ray_l.z();  // z_c0 = Z_rect * k
    p.rho_hat = d / (rect.fb() * k);
    p.sigma_rho = opt.sigma_disparity_px / (rect.fb() * k);
  }

  if (p.epipolar_error_px > opt.max_epipolar_px) {
    p.reason = RejectReason::kEpipolar;
    return p;
  }
  if (!(d > 0) || !(p.rho_hat > 0)) {
    p.reason = RejectReason::kNegativeDepth;
    return p;
  }
  const double max_disp = opt.max_disparity_px > 0 ? opt.max_disparity_px : rect.fb() / opt.min_depth_m;
  // Far points carry little metric information: below sigma_d / max_rel_sigma a disparity's
  // own noise is a larger relative error than a useful prior may have.
  const double min_disp = std::max(opt.min_disparity_px, opt.max_rel_sigma > 0 ? opt.sigma_disparity_px / opt.max_rel_sigma : 0.0);
  if (d < min_disp || d > max_disp) {
    p.reason = RejectReason::kDisparityRange;
    return p;
  }
  const double z_c0 = 1.0 / p.rho_hat;
  if (z_c0 < opt.min_depth_m || z_c0 > opt.max_depth_m) {
    p.reason = RejectReason::kDepthRange;
    return p;
  }
  // Reprojection consistency in both raw images (catches distortion-model inversion failures
  // and points that fall off an image).
  const Vec3 X_l = ray_l * (z_c0 / ray_l.z());  // ray_l has z = k, not 1
  const Vec3 X_r = rect.T_l_r().inverse() * X_l;
  Vec2 uv_l, uv_r;
  const bool ok_l = rect.left().model.project(X_l, &uv_l);
  const bool ok_r = rect.right().model.project(X_r, &uv_r);
  if (!ok_l || !ok_r) {
    p.reason = RejectReason::kNegativeDepth;
    p.reprojection_error_px = INFINITY;
    return p;
  }
  p.reprojection_error_px = std::max((uv_l - c.uv_rgb).norm(), (uv_r - c.uv_tir).norm());
  if (p.reprojection_error_px > opt.max_reprojection_px) p.reason = RejectReason::kReprojection;
  return p;
}

void triangulate_matches(const MatchSet& set, const StereoRectifier& rect, const TriangulationOptions& opt,
                         std::vector<MatchPoint>* priors, std::vector<MatchPoint>* seeds) {
  for (const auto& c : set.matches) {
    MatchPoint p = triangulate_match(c, rect, opt);
    (p.is_prior() ? priors : seeds)->push_back(p);
  }
}

}  // namespace vti::matching
