#pragma once
// A small RGB/TIR rig for the matching tests: different intrinsics, resolutions and radtan
// distortion, a 0.3 m baseline and a slight relative rotation, as on the real rig.
#include "core/geometry/calibration.hpp"

namespace vti::matching::test {

inline CameraCalibration make_rgb_cam() {
  CameraCalibration c;
  c.label = "cam0";
  c.model.width = 720;
  c.model.height = 540;
  c.model.fx = 520;
  c.model.fy = 518;
  c.model.cx = 361;
  c.model.cy = 268;
  c.model.distortion = Distortion::kRadtan;
  c.model.coeffs = {-0.08, 0.02, 0.0005, -0.0003};
  c.T_b_c = SE3(so3::exp(Vec3(0.003, -0.002, 0.001)), Vec3(0.05, 0.0, 0.0));
  c.modality = Modality::kRgb;
  return c;
}

inline CameraCalibration make_tir_cam() {
  CameraCalibration c;
  c.label = "cam3";
  c.model.width = 640;
  c.model.height = 512;
  c.model.fx = 450;
  c.model.fy = 451;
  c.model.cx = 322;
  c.model.cy = 254;
  c.model.distortion = Distortion::kRadtan;
  c.model.coeffs = {-0.12, 0.05, -0.0004, 0.0002};
  c.T_b_c = SE3(so3::exp(Vec3(-0.004, 0.006, -0.002)), Vec3(0.35, 0.004, -0.003));
  c.modality = Modality::kThermal;
  c.bit_depth = 8;
  return c;
}

/// Identical pinhole cameras side by side (rectification is the identity).
inline CameraCalibration make_pinhole(const std::string& label, int w, int h, double f, double x_offset) {
  CameraCalibration c;
  c.label = label;
  c.model.width = w;
  c.model.height = h;
  c.model.fx = c.model.fy = f;
  c.model.cx = (w - 1) * 0.5;
  c.model.cy = (h - 1) * 0.5;
  c.T_b_c = SE3(Quat::Identity(), Vec3(x_offset, 0, 0));
  return c;
}

}  // namespace vti::matching::test
