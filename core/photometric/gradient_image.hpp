#pragma once
// One pyramid level: intensity and its central-difference gradient, interleaved per pixel
// (I, dI/dx, dI/dy) so a bilinear lookup touches one cache line per row, as in DSO.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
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

namespace detail {
/// The bilinear blend shared by both image types, so that they agree bit for bit.
inline Eigen::Vector3d bilinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                const Eigen::Vector3d& d, double dx, double dy, bool exact_gradient) {
  Eigen::Vector3d out = (1 - dx) * (1 - dy) * a + dx * (1 - dy) * b + (1 - dx) * dy * c + dx * dy * d;
  if (exact_gradient) {
    out[1] = (1 - dy) * (b[0] - a[0]) + dy * (d[0] - c[0]);
    out[2] = (1 - dx) * (c[0] - a[0]) + dx * (d[0] - b[0]);
  }
  return out;
}
}  // namespace detail

/// Bilinear interpolation of (I, gx, gy). The caller guarantees 0 <= x < w-1, 0 <= y < h-1.
/// With `exact_gradient` the gradient is the derivative of the bilinear intensity surface itself
/// (piecewise smooth; used by Jacobian tests to check the chain rule exactly); otherwise it is the
/// bilinear interpolation of the central differences (smoother, DSO's choice).
inline Eigen::Vector3d interpolate(const GradientImage& im, double x, double y, bool exact_gradient = false) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const double dx = x - ix, dy = y - iy;
  const Eigen::Vector3f* p = &im.data[static_cast<size_t>(iy) * im.w + ix];
  return detail::bilinear(p[0].cast<double>(), p[1].cast<double>(), p[im.w].cast<double>(),
                          p[im.w + 1].cast<double>(), dx, dy, exact_gradient);
}

/// A view of a float intensity image (row-major, contiguous; not owned) that yields the same
/// (I, gx, gy) as the GradientImage made from it, computing the central differences on the fly.
/// The window's residuals read their targets through it: a third of the bytes of the interleaved
/// image (the window's 16 full-resolution targets: ~63 -> 21 MiB of scattered reads).
struct IntensityImage {
  int w = 0, h = 0;
  const float* data = nullptr;

  /// A view of a CV_32FC1 continuous image, which must outlive the view.
  static IntensityImage of(const cv::Mat& grey_f32);
  bool inside(double x, double y, double border) const {
    return x >= border && y >= border && x < w - 1 - border && y < h - 1 - border;
  }
  /// (I, gx, gy) at an integer pixel: central differences, one-sided at the edges. The one
  /// definition of the gradient: make_gradient_image stores these values.
  Eigen::Vector3f at(int x, int y) const {
    const float* r = data + static_cast<size_t>(y) * w;
    if (x > 0 && x < w - 1 && y > 0 && y < h - 1) return interior(r + x, w);
    const float* ru = y > 0 ? r - w : r;
    const float* rd = y < h - 1 ? r + w : r;
    const int xl = x > 0 ? x - 1 : x, xr = x < w - 1 ? x + 1 : x;
    const float sx = (x > 0 && x < w - 1) ? 0.5f : 1.0f, sy = (y > 0 && y < h - 1) ? 0.5f : 1.0f;
    return Eigen::Vector3f(r[x], sx * (r[xr] - r[xl]), sy * (rd[x] - ru[x]));
  }
  /// at() for a pixel off the edges, `p` pointing at it in an image of row stride `w`.
  static Eigen::Vector3f interior(const float* p, int w) {
    return Eigen::Vector3f(p[0], 0.5f * (p[1] - p[-1]), 0.5f * (p[w] - p[-w]));
  }
};

/// interpolate() for an IntensityImage: the same value bit for bit as on its GradientImage.
inline Eigen::Vector3d interpolate(const IntensityImage& im, double x, double y, bool exact_gradient = false) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const double dx = x - ix, dy = y - iy;
  if (ix < 1 || iy < 1 || ix + 2 >= im.w || iy + 2 >= im.h)
    return detail::bilinear(im.at(ix, iy).cast<double>(), im.at(ix + 1, iy).cast<double>(),
                            im.at(ix, iy + 1).cast<double>(), im.at(ix + 1, iy + 1).cast<double>(), dx, dy,
                            exact_gradient);
  // Interior (every lookup of the window's residuals): no edge cases.
  const float* p = im.data + static_cast<size_t>(iy) * im.w + ix;
  const Eigen::Vector3f a = IntensityImage::interior(p, im.w), b = IntensityImage::interior(p + 1, im.w);
  const Eigen::Vector3f c = IntensityImage::interior(p + im.w, im.w), d = IntensityImage::interior(p + im.w + 1, im.w);
  return detail::bilinear(a.cast<double>(), b.cast<double>(), c.cast<double>(), d.cast<double>(), dx, dy,
                          exact_gradient);
}

/// A bilinear lookup's top-left sample and weights. Lookups at the same fractional offset share
/// them (a pattern shifted by whole pixels), so they are computed once and read per pixel. The
/// intensity has interpolate()'s arithmetic, so the same value bit for bit.
struct BilinearLookup {
  const Eigen::Vector3f* top_left = nullptr;
  int stride = 0;
  double w00 = 0, w10 = 0, w01 = 0, w11 = 0;
  /// The caller guarantees 0 <= x < w-1, 0 <= y < h-1 (and so for every shifted read).
  static BilinearLookup at(const GradientImage& im, double x, double y) {
    const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
    const double dx = x - ix, dy = y - iy;
    return {&im.data[static_cast<size_t>(iy) * im.w + ix], im.w, (1 - dx) * (1 - dy), dx * (1 - dy), (1 - dx) * dy,
            dx * dy};
  }
  /// The intensity at the lookup shifted by (sx, sy) whole pixels.
  double intensity(int sx = 0, int sy = 0) const {
    const Eigen::Vector3f* p = top_left + sy * stride + sx;
    return w00 * p[0][0] + w10 * p[1][0] + w01 * p[stride][0] + w11 * p[stride + 1][0];
  }
};

/// The intensity channel of interpolate() alone, with the same arithmetic (so the same value bit
/// for bit): for the searches that only compare intensities, a third of the work.
inline double interpolate_intensity(const GradientImage& im, double x, double y) {
  return BilinearLookup::at(im, x, y).intensity();
}

/// DSO's gradient-dependent weight: residuals on strong edges count less, since a sub-pixel
/// misalignment there creates a large intensity error that says little about the pose.
inline double gradient_weight(double grad_sq, double c) { return std::sqrt(c * c / (c * c + grad_sq)); }

}  // namespace vti::photometric
