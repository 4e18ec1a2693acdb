#pragma once
// Pinhole camera with the distortion models Kalibr names "radtan" (plumb-bob, k1 k2 p1 p2) and
// "equidistant" (Kannala-Brandt/OpenCV fisheye, k1..k4), plus "none".
// Pixel convention: (0,0) is the centre of the top-left pixel (OpenCV, Kalibr).
#include <array>
#include <string>

#include "core/geometry/lie.hpp"

namespace vti {

using Mat2 = Eigen::Matrix2d;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat32 = Eigen::Matrix<double, 3, 2>;

enum class Distortion { kNone, kRadtan, kEquidistant };

/// Kalibr names: "radtan", "equidistant", "none". Throws vti::Error naming the value otherwise.
Distortion parse_distortion(const std::string& name);
std::string distortion_name(Distortion d);

struct CameraModel {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Distortion distortion = Distortion::kNone;
  std::array<double, 4> coeffs{0, 0, 0, 0};  ///< radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4

  /// Normalised undistorted (x, y) -> distorted (x, y). J = d(out)/d(in).
  Vec2 distort(const Vec2& xn, Mat2* J = nullptr) const;
  /// Inverse of distort by Gauss-Newton; false if it does not converge.
  bool undistort(const Vec2& xd, Vec2* xn) const;

  /// Camera-frame point -> pixel. False when the point is behind the camera (z <= 1e-6).
  /// J = d(uv)/d(p_c). The pixel may still be outside the image; see in_image.
  bool project(const Vec3& p_c, Vec2* uv, Mat23* J = nullptr) const;
  /// Pixel -> ray with z = 1. J = d(ray)/d(uv).
  bool unproject(const Vec2& uv, Vec3* ray, Mat32* J = nullptr) const;

  bool in_image(const Vec2& uv, double border = 0.0) const {
    return uv.x() >= border && uv.y() >= border && uv.x() <= width - 1 - border && uv.y() <= height - 1 - border;
  }
  /// Intrinsics for an image resampled by `s` (pyramid levels, smaller profiles).
  /// Keeps the pixel-centre convention: c' = (c + 0.5) * s - 0.5.
  CameraModel scaled(double s) const;
  Eigen::Matrix3d K() const;
};

}  // namespace vti
