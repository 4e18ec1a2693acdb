#pragma once
// The matcher's dense, modality-robust descriptor (NGF2): the normalised gradient field in the
// doubled-angle form (cos 2t, sin 2t) * g^2/(g^2+eps^2) (Haber & Modersitzki 2006) at two
// scales. The fine half pools the field of the sigma-1 image in 5x5 boxes on a 4x4 grid of cells
// 4 px apart; the coarse half the field of a sigma-2 image in 9x9 boxes 8 px apart, scaled by
// `coarse_weight` (64 elements in all). The descriptor of a pixel is the concatenation of the
// field's channels at those offsets, L2-normalised. The doubled angle makes it invariant to a
// contrast polarity flip (I -> 255 - I), which RGB against thermal edges need.
#include <opencv2/core.hpp>
#include <vector>

namespace vti::matching {

class DenseDescriptor {
 public:
  /// `image` is CV_8UC1 (or CV_32FC1 on a 0..255 scale). `ngf_eps`: the edge scale (0..255
  /// gradient units): gradients well above it count fully, weaker ones (texture) less.
  /// `coarse_weight`: the coarse half relative to the fine half.
  explicit DenseDescriptor(const cv::Mat& image, float ngf_eps = 4.f, float coarse_weight = 1.0f);
  /// The same, with the image's smoothed_gradients() already computed (the matcher needs them
  /// too and computes them once).
  DenseDescriptor(const cv::Mat& image, float ngf_eps, float coarse_weight, const cv::Mat& gx_sigma1, const cv::Mat& gy_sigma1);
  /// Sobel/8 gradients of the sigma-1 Gaussian-smoothed image (CV_32F, borders replicated).
  static void smoothed_gradients(const cv::Mat& image, cv::Mat* gx, cv::Mat* gy);

  int width() const { return width_; }
  int height() const { return height_; }
  int size() const { return static_cast<int>(elements_.size()); }
  /// Pixels nearer the border than this have no full descriptor.
  int radius() const { return radius_; }
  bool valid(int x, int y) const {
    return x >= radius_ && y >= radius_ && x < width_ - radius_ && y < height_ - radius_;
  }
  /// Writes the normalised descriptor at (x, y) into out[0..size()). Returns its energy before
  /// normalisation (0 = featureless, the descriptor is then all zeros).
  float extract(int x, int y, float* out) const;
  /// Every descriptor of row y at once, element-major: element k of pixel x at out[k * width() + x]
  /// (out holds size() * width() floats), with each pixel's energy in energy[x] (width() floats).
  /// The values are extract()'s, bit for bit; pixels without a full descriptor get zeros.
  void extract_row(int y, float* out, float* energy) const;
  /// The descriptor at a sub-pixel column x (linear interpolation of the field between the two
  /// neighbouring columns, then the same normalisation). valid() must hold for both columns.
  float extract_subpixel(double x, int y, float* out) const;
  /// extract_subpixel() at `count` columns xs of row y at once, element-major like extract_row
  /// (element k of position j at out[k * count + j], energies in energy[0..count)), bit for bit.
  void extract_subpixel_many(const double* xs, int count, int y, float* out, float* energy) const;
  /// Which side of the pixel descriptor element i samples: -1 / 0 / +1 along x and along y
  /// (0 = the centre column or row). Lets a matcher compare half-windows (depth-edge check).
  int side_x(int i) const { return side_x_[i]; }
  int side_y(int i) const { return side_y_[i]; }
  /// The descriptor of the horizontally mirrored image (x -> width() - 1 - x), from this one's
  /// field: each channel's plane is flipped, the sine of the doubled angle changing sign.
  /// Equals DenseDescriptor(mirror(image), ...) up to float rounding, at the cost of a copy.
  DenseDescriptor mirrored() const;

 private:
  int width_ = 0, height_ = 0, channels_ = 0, radius_ = 0;
  float normalise(float* out) const;
  // The channels' planes of height x width, stacked (one CV_32F block of channels * height rows):
  // a cv::Mat rather than a vector so that it is not zero-filled before being written.
  cv::Mat field_;
  std::vector<int> elements_;  // per descriptor element: its linear offset into field_ from the pixel
  std::vector<int> side_x_, side_y_;  // per descriptor element
  // Per channel: the sign it takes under mirroring (mirrored()).
  std::vector<float> mirror_sign_;
};

}  // namespace vti::matching
