#include "eval/calib/projection.hpp"

namespace vti::calib {

SE3 pose_from_vector(const double* v) {
  const Vec3 aa(v[0], v[1], v[2]);
  const double a = aa.norm();
  const Mat3 R = a < 1e-15 ? Mat3::Identity() : Eigen::AngleAxisd(a, aa / a).toRotationMatrix();
  return SE3(R, Vec3(v[3], v[4], v[5]));
}

void pose_to_vector(const SE3& T, double* v) {
  const Eigen::AngleAxisd aa(T.so3());
  const Vec3 w = aa.angle() * aa.axis();
  for (int i = 0; i < 3; ++i) v[i] = w[i], v[3 + i] = T.translation()[i];
}

CameraModel model_from_block(const double* k, Distortion model, const CameraModel& base) {
  CameraModel m = base;
  m.fx = k[0], m.fy = k[1], m.cx = k[2], m.cy = k[3];
  m.distortion = model;
  for (int i = 0; i < 4; ++i) m.coeffs[i] = k[4 + i];
  return m;
}

void model_to_block(const CameraModel& m, double* k) {
  k[0] = m.fx, k[1] = m.fy, k[2] = m.cx, k[3] = m.cy;
  for (int i = 0; i < 4; ++i) k[4 + i] = m.coeffs[i];
}

}  // namespace vti::calib
