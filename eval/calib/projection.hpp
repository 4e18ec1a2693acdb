#pragma once
// The pinhole-radtan and pinhole-equidistant projections as templates (Ceres autodiff), the same
// formulas as vti::CameraModel::distort. Intrinsics block: fx fy cx cy d0 d1 d2 d3.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "core/geometry/camera.hpp"

namespace vti::calib {

constexpr int kIntrinsics = 8;

template <class T>
bool project_point(Distortion model, const T* k, const T* p, T* uv) {
  if (p[2] <= T(1e-6)) return false;
  const T x = p[0] / p[2], y = p[1] / p[2];
  T xd = x, yd = y;
  if (model == Distortion::kRadtan) {
    const T r2 = x * x + y * y;
    const T radial = T(1) + k[4] * r2 + k[5] * r2 * r2;
    xd = x * radial + T(2) * k[6] * x * y + k[7] * (r2 + T(2) * x * x);
    yd = y * radial + k[6] * (r2 + T(2) * y * y) + T(2) * k[7] * x * y;
  } else if (model == Distortion::kEquidistant) {
    const T r2 = x * x + y * y;
    if (r2 > T(1e-18)) {
      const T r = ceres::sqrt(r2);
      const T th = ceres::atan(r);
      const T th2 = th * th;
      const T s = th * (T(1) + th2 * (k[4] + th2 * (k[5] + th2 * (k[6] + th2 * k[7])))) / r;
      xd = s * x, yd = s * y;
    }
  }
  uv[0] = k[0] * xd + k[2];
  uv[1] = k[1] * yd + k[3];
  return true;
}

/// p_c = R(aa) p + t for a 6-vector (angle-axis, translation).
template <class T>
void transform_point(const T* pose, const T* p, T* out) {
  ceres::AngleAxisRotatePoint(pose, p, out);
  out[0] += pose[3], out[1] += pose[4], out[2] += pose[5];
}

/// Board point -> cam0 (board pose) -> camera i (its pose relative to cam0; null for cam0).
struct ReprojectionCost {
  ReprojectionCost(Distortion model, const Vec3& X, const Vec2& uv) : model_(model), X_(X), uv_(uv) {}

  template <class T>
  bool operator()(const T* k, const T* board, const T* extr, T* r) const {
    const T X[3] = {T(X_.x()), T(X_.y()), T(X_.z())};
    T p0[3], p[3], uv[2];
    transform_point(board, X, p0);
    transform_point(extr, p0, p);
    if (!project_point(model_, k, p, uv)) return false;
    r[0] = uv[0] - T(uv_.x()), r[1] = uv[1] - T(uv_.y());
    return true;
  }
  template <class T>
  bool operator()(const T* k, const T* board, T* r) const {
    const T X[3] = {T(X_.x()), T(X_.y()), T(X_.z())};
    T p[3], uv[2];
    transform_point(board, X, p);
    if (!project_point(model_, k, p, uv)) return false;
    r[0] = uv[0] - T(uv_.x()), r[1] = uv[1] - T(uv_.y());
    return true;
  }

  Distortion model_;
  Vec3 X_;
  Vec2 uv_;
};

/// Pose 6-vector (angle-axis, translation) <-> SE3.
SE3 pose_from_vector(const double* v);
void pose_to_vector(const SE3& T, double* v);

/// Intrinsics block <-> CameraModel (width/height kept from `base`).
CameraModel model_from_block(const double* k, Distortion model, const CameraModel& base);
void model_to_block(const CameraModel& m, double* k);

}  // namespace vti::calib
