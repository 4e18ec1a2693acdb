#include "core/geometry/camera.hpp"

#include <cmath>

#include "core/common/error.hpp"

namespace vti {

Distortion parse_distortion(const std::string& name) {
  if (name == "radtan" || name == "plumb_bob" || name == "radial-tangential") return Distortion::kRadtan;
  if (name == "equidistant" || name == "fisheye") return Distortion::kEquidistant;
  if (name == "none") return Distortion::kNone;
  throw Error("unknown distortion model '" + name + "' (supported: radtan, equidistant, none)");
}

std::string distortion_name(Distortion d) {
  switch (d) {
    case Distortion::kRadtan: return "radtan";
    case Distortion::kEquidistant: return "equidistant";
    default: return "none";
  }
}

Vec2 CameraModel::distort(const Vec2& xn, Mat2* J) const {
  const double x = xn.x(), y = xn.y();
  switch (distortion) {
    case Distortion::kNone:
      if (J) J->setIdentity();
      return xn;
    case Distortion::kRadtan: {
      const double k1 = coeffs[0], k2 = coeffs[1], p1 = coeffs[2], p2 = coeffs[3];
      const double r2 = x * x + y * y;
      const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
      const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
      const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
      if (J) {
        const double dradial_dr2 = k1 + 2.0 * k2 * r2;
        (*J)(0, 0) = radial + x * dradial_dr2 * 2.0 * x + 2.0 * p1 * y + p2 * 6.0 * x;
        (*J)(0, 1) = x * dradial_dr2 * 2.0 * y + 2.0 * p1 * x + p2 * 2.0 * y;
        (*J)(1, 0) = y * dradial_dr2 * 2.0 * x + p1 * 2.0 * x + 2.0 * p2 * y;
        (*J)(1, 1) = radial + y * dradial_dr2 * 2.0 * y + p1 * 6.0 * y + 2.0 * p2 * x;
      }
      return Vec2(xd, yd);
    }
    case Distortion::kEquidistant: {
      const double k1 = coeffs[0], k2 = coeffs[1], k3 = coeffs[2], k4 = coeffs[3];
      const double r2 = x * x + y * y;
      const double r = std::sqrt(r2);
      if (r < 1e-9) {
        // theta_d/r -> 1 as r -> 0.
        if (J) J->setIdentity();
        return xn;
      }
      const double th = std::atan(r);
      const double th2 = th * th;
      const double poly = 1.0 + th2 * (k1 + th2 * (k2 + th2 * (k3 + th2 * k4)));
      const double thd = th * poly;
      const double s = thd / r;
      if (J) {
        const double dthd_dth = 1.0 + th2 * (3.0 * k1 + th2 * (5.0 * k2 + th2 * (7.0 * k3 + th2 * 9.0 * k4)));
        const double dth_dr = 1.0 / (1.0 + r2);
        const double ds_dr = (dthd_dth * dth_dr * r - thd) / r2;
        // d(s*x)/dx = s + x * ds/dr * x/r
        (*J)(0, 0) = s + x * ds_dr * x / r;
        (*J)(0, 1) = x * ds_dr * y / r;
        (*J)(1, 0) = y * ds_dr * x / r;
        (*J)(1, 1) = s + y * ds_dr * y / r;
      }
      return Vec2(s * x, s * y);
    }
  }
  return xn;
}

bool CameraModel::undistort(const Vec2& xd, Vec2* xn) const {
  if (distortion == Distortion::kNone) {
    *xn = xd;
    return true;
  }
  Vec2 x = xd;  // the distortion is small, so the distorted point is a good start
  for (int it = 0; it < 30; ++it) {
    Mat2 J;
    const Vec2 r = distort(x, &J) - xd;
    if (r.squaredNorm() < 1e-24) break;
    const Vec2 step = J.lu().solve(r);
    if (!step.allFinite()) return false;
    x -= step;
  }
  Mat2 J;
  if ((distort(x, &J) - xd).norm() > 1e-9 || !x.allFinite()) return false;
  *xn = x;
  return true;
}

bool CameraModel::project(const Vec3& p, Vec2* uv, Mat23* J) const {
  if (p.z() <= 1e-6) return false;
  const double iz = 1.0 / p.z();
  const Vec2 xn(p.x() * iz, p.y() * iz);
  Mat2 Jd;
  const Vec2 xd = distort(xn, J ? &Jd : nullptr);
  *uv = Vec2(fx * xd.x() + cx, fy * xd.y() + cy);
  if (J) {
    Mat23 Jn;
    Jn << iz, 0, -p.x() * iz * iz, 0, iz, -p.y() * iz * iz;
    Mat2 Kf = Mat2::Zero();
    Kf(0, 0) = fx;
    Kf(1, 1) = fy;
    *J = Kf * Jd * Jn;
  }
  return true;
}

bool CameraModel::unproject(const Vec2& uv, Vec3* ray, Mat32* J) const {
  const Vec2 xd((uv.x() - cx) / fx, (uv.y() - cy) / fy);
  Vec2 xn;
  if (!undistort(xd, &xn)) return false;
  *ray = Vec3(xn.x(), xn.y(), 1.0);
  if (J) {
    Mat2 Jd;
    distort(xn, &Jd);
    Mat2 Kinv = Mat2::Zero();
    Kinv(0, 0) = 1.0 / fx;
    Kinv(1, 1) = 1.0 / fy;
    J->setZero();
    J->topRows<2>() = Jd.inverse() * Kinv;  // inverse-function theorem
  }
  return true;
}

CameraModel CameraModel::scaled(double s) const {
  CameraModel c = *this;
  c.fx = fx * s;
  c.fy = fy * s;
  c.cx = (cx + 0.5) * s - 0.5;
  c.cy = (cy + 0.5) * s - 0.5;
  c.width = static_cast<int>(std::lround(width * s));
  c.height = static_cast<int>(std::lround(height * s));
  return c;
}

Eigen::Matrix3d CameraModel::K() const {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = fx;
  K(1, 1) = fy;
  K(0, 2) = cx;
  K(1, 2) = cy;
  return K;
}

}  // namespace vti
