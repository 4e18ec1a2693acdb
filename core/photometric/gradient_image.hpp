#pragma once
// One pyramid level: intensity and its central-difference gradient, interleaved per pixel
// (I, dI/dx, dI/dy) so a bilinear lookup touches one cache line per row, as in DSO.
#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace vti::photometric {

struct GradientImage {
  int w = 0, h = 0;
  std::vector<Eigen::Vector3f> data;  ///< row-major, (I, gx, gy)

  const Eigen::Vector3f& at(int x, int y) const { return data[static_cast<size_t>(y) * w + x]; }
  float intensity(int x, int y) const { return at(x, y)[0]; }
  float grad_sq(int x, int y) const {
    const auto& v = at(x, y);
    return v[1] * v[1] + v[2] * v[2];
  }
  /// True when bilinear lookups at (x, y) and the pattern around it stay inside.
  bool inside(double x, double y, double border) const {
    return x >= border && y >= border && x < w - 1 - border && y < h - 1 - border;
  }
};

/// Bilinear interpolation of (I, gx, gy). The caller guarantees 0 <= x < w-1, 0 <= y < h-1.
/// With `exact_gradient` the gradient is the derivative of the bilinear intensity surface itself
/// (piecewise smooth; used by Jacobian tests to check the chain rule exactly); otherwise it is the
/// bilinear interpolation of the central differences (smoother, DSO's choice).
inline Eigen::Vector3d interpolate(const GradientImage& im, double x, double y, bool exact_gradient = false) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const double dx = x - ix, dy = y - iy;
  const Eigen::Vector3f* p = &im.data[static_cast<size_t>(iy) * im.w + ix];
  const Eigen::Vector3d a = p[0].cast<double>(), b = p[1].cast<double>();
  const Eigen::Vector3d c = p[im.w].cast<double>(), d = p[im.w + 1].cast<double>();
  Eigen::Vector3d out = (1 - dx) * (1 - dy) * a + dx * (1 - dy) * b + (1 - dx) * dy * c + dx * dy * d;
  if (exact_gradient) {
    out[1] = (1 - dy) * (b[0] - a[0]) + dy * (d[0] - c[0]);
    out[2] = (1 - dx) * (c[0] - a[0]) + dx * (d[0] - b[0]);
  }
  return out;
}

/// The intensity channel of interpolate() alone, with the same arithmetic (so the same value bit
/// for bit): for the searches that only compare intensities, a third of the work.
inline double interpolate_intensity(const GradientImage& im, double x, double y) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const double dx = x - ix, dy = y - iy;
  const Eigen::Vector3f* p = &im.data[static_cast<size_t>(iy) * im.w + ix];
  const double a = p[0][0], b = p[1][0], c = p[im.w][0], d = p[im.w + 1][0];
  return (1 - dx) * (1 - dy) * a + dx * (1 - dy) * b + (1 - dx) * dy * c + dx * dy * d;
}

/// DSO's gradient-dependent weight: residuals on strong edges count less, since a sub-pixel
/// misalignment there creates a large intensity error that says little about the pose.
inline double gradient_weight(double grad_sq, double c) { return std::sqrt(c * c / (c * c + grad_sq)); }

}  // namespace vti::photometric
