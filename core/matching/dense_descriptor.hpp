#pragma once
// Dense, modality-robust descriptors for cross-spectral matching. Each kind turns an 8-bit
// image into a multi-channel float field; the descriptor of a pixel is the concatenation of the
// field's channels at a fixed set of offsets around it, then normalised. All kinds are invariant
// to a contrast polarity flip (I -> 255 - I) by construction:
//
//  - kGoh: histogram of gradient orientation modulo pi (8 bins, soft assignment), magnitude
//    weighted, pooled in 4x4-pixel cells on a 4x4 cell grid (a HOG/SIFT layout, but with
//    orientation folded to [0, pi) so a flipped edge falls in the same bin).
//  - kNgf: normalised gradient field in the doubled-angle form (cos 2t, sin 2t) * g^2/(g^2+eps^2)
//    (Haber & Modersitzki 2006), pooled in the same cells: 2 channels, cheap.
//  - kLss: local self-similarity (Shechtman & Irani 2007, in the dense spirit of DASC): channel k
//    is exp(-SSD(patch(p), patch(p + o_k)) / v(p)), comparing the image with itself, so it
//    carries structure but no intensity or polarity; sampled on a 3x3 grid, zero-mean, L2.
//  - kNgf2: NGF at two scales: the fine one above and the field of a twice-smoothed image pooled
//    in 9-px cells 8 px apart, weighted by `coarse_weight` (64-d).
//  - kDasc: dense adaptive self-correlation (Kim et al. 2015) with box patch weights: channel k is
//    the NCC of the 5x5 patches at p - h_k and p + h_k (8 half-offsets up to 4 px),
//    sampled on the 4x4 cell grid, zero-mean, L2 (128-d).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace vti::matching {

enum class DescriptorKind { kGoh, kNgf, kLss, kDasc, kNgf2 };
DescriptorKind parse_descriptor_kind(const std::string& name);  // one of descriptor_kind_names()
std::string descriptor_kind_name(DescriptorKind k);
/// Every kind's name ("goh", "ngf", "ngf2", "lss", "dasc"): the matchers' registry, the config's
/// allowed values and the benchmarks' "all" come from this one list.
const std::vector<std::string>& descriptor_kind_names();

class DenseDescriptor {
 public:
  /// `image` is CV_8UC1 (or CV_32FC1 on a 0..255 scale). `ngf_eps`: NGF's edge scale (0..255
  /// gradient units): gradients well above it count fully, weaker ones (texture) less.
  /// `coarse_weight`: kNgf2's coarse half relative to its fine half.
  DenseDescriptor(const cv::Mat& image, DescriptorKind kind, float ngf_eps = 4.f, float coarse_weight = 1.0f);
  /// The same, with the image's smoothed_gradients() already computed (GOH, NGF and NGF2 are
  /// built from them; the matcher needs them too and computes them once).
  DenseDescriptor(const cv::Mat& image, DescriptorKind kind, float ngf_eps, float coarse_weight, const cv::Mat& gx_sigma1,
                  const cv::Mat& gy_sigma1);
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
  /// field: each channel's plane is flipped and mapped to its mirror channel (NGF's sine of the
  /// doubled angle changes sign, GOH's orientation bins and the self-similarity offsets swap).
  /// Equals DenseDescriptor(mirror(image), ...) up to float rounding, at the cost of a copy.
  DenseDescriptor mirrored() const;

 private:
  int width_ = 0, height_ = 0, channels_ = 0, radius_ = 0;
  bool zero_mean_ = false;
  float clip_ = 0.f;
  float normalise(float* out) const;
  // The channels' planes of height x width, stacked (one CV_32F block of channels * height rows):
  // a cv::Mat rather than a vector so that it is not zero-filled before being written.
  cv::Mat field_;
  std::vector<int> elements_;  // per descriptor element: its linear offset into field_ from the pixel
  std::vector<int> side_x_, side_y_;  // per descriptor element
  // Per channel: the channel that holds its mirror image, and the sign it takes (mirrored()).
  std::vector<int> mirror_channel_;
  std::vector<float> mirror_sign_;
};

}  // namespace vti::matching
