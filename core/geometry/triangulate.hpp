#pragma once
// Two-view triangulation with first-order uncertainty, and the rectified-stereo shortcut.
//
// Inverse depth is rho = 1 / z with z the depth along the optical axis of camera a (the
// host camera), matching the DSO/DM-VIO point parametrisation p_a = ray(u_a) / rho with ray z = 1.
#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"

namespace vti {

struct TriangulationOptions {
  int max_iterations = 10;           ///< Gauss-Newton steps refining the linear (DLT) estimate
  double min_parallax_deg = 0.05;    ///< below this the rays are treated as parallel: no depth
  double max_reprojection_px = 3.0;  ///< a refined point worse than this in either view fails

  template <class V>
  void visit(V& v) {
    v.field("max_iterations", max_iterations, "Gauss-Newton refinement steps after the DLT", 0, 100);
    v.field("min_parallax_deg", min_parallax_deg, "minimum angle between the two rays [deg]", 0.0, 90.0);
    v.field("max_reprojection_px", max_reprojection_px, "maximum reprojection error in either view [px]", 0.0, 1e3);
  }
};

struct Triangulation {
  bool ok = false;
  Vec3 p_a = Vec3::Zero();         ///< point in camera a
  double depth = 0;                ///< z in camera a [m]
  double inv_depth = 0;            ///< 1 / depth [1/m]
  double depth_sigma = 0;          ///< first-order standard deviation of depth [m]
  double inv_depth_sigma = 0;      ///< first-order standard deviation of inverse depth [1/m]
  double parallax_deg = 0;         ///< angle between the two viewing rays
  double reprojection_px = 0;      ///< larger of the two views' reprojection errors after refinement
  Mat3 cov_p_a = Mat3::Zero();     ///< covariance of p_a from sigma_px on both pixels
};

/// Triangulates pixel uv_a in camera a and uv_b in camera b, with T_a_b the pose of camera b in
/// camera a. Linear DLT on undistorted rays, then Gauss-Newton on the pixel reprojection errors
/// of both views; the covariance is sigma_px^2 (J^T J)^-1 at the solution (each pixel coordinate
/// independent with standard deviation sigma_px). ok = false when the rays are near parallel, the
/// point lies behind either camera, or the refinement leaves a large reprojection error.
Triangulation triangulate(const CameraModel& cam_a, const Vec2& uv_a, const CameraModel& cam_b, const Vec2& uv_b,
                          const SE3& T_a_b, double sigma_px, const TriangulationOptions& options = {});

/// Linear (DLT) triangulation of two rays (any scale) with T_a_b; returns false when degenerate.
bool triangulate_dlt(const Vec3& ray_a, const Vec3& ray_b, const SE3& T_a_b, Vec3* p_a);

struct InverseDepth {
  double rho = 0;    ///< inverse depth [1/m]
  double sigma = 0;  ///< its standard deviation [1/m]
};

/// Rectified stereo: rho = d / (f * B), sigma_rho = sigma_d / (f * B) (exact, since rho is linear
/// in the disparity d = u_left - u_right).
inline InverseDepth inverse_depth_from_disparity(double disparity_px, double focal_px, double baseline_m,
                                                 double sigma_disparity_px) {
  const double fb = focal_px * baseline_m;
  return {disparity_px / fb, sigma_disparity_px / fb};
}

}  // namespace vti
