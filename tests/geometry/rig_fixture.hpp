#pragma once
// An RGB-like and a TIR-like camera with different intrinsics, resolutions and distortion
// models, 0.3 m apart with a few degrees of relative rotation (our cam0/cam3 pair).
#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"

namespace vti::test {

inline CameraModel rgb_like_camera() {
  CameraModel c;
  c.width = 752;
  c.height = 480;
  c.fx = 458.654;
  c.fy = 457.296;
  c.cx = 367.215;
  c.cy = 248.375;
  c.distortion = Distortion::kRadtan;
  c.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  return c;
}

inline CameraModel tir_like_camera() {
  CameraModel c;
  c.width = 640;
  c.height = 512;
  c.fx = 410.0;
  c.fy = 411.5;
  c.cx = 322.1;
  c.cy = 254.7;
  c.distortion = Distortion::kEquidistant;
  c.coeffs = {-0.012, 0.041, -0.035, 0.009};
  return c;
}

/// Left camera in the body frame: camera z forward = body x (a typical forward-looking rig).
inline SE3 T_b_left() {
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // columns: camera x, y, z in body coordinates
  return SE3(R, Vec3(0.05, 0.15, 0.02));
}

/// Right camera: 0.3 m along the left camera's x, slightly off-axis, rotated by a few degrees.
inline SE3 T_b_right() {
  const SE3 T_l_r(so3::exp(Vec3(0.015, -0.035, 0.02)), Vec3(0.3, 0.012, -0.008));
  return T_b_left() * T_l_r;
}

}  // namespace vti::test
