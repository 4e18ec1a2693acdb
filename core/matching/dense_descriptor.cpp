#include "core/matching/dense_descriptor.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/common/simd_clones.hpp"

namespace vti::matching {

namespace {

cv::Mat to_float_smoothed(const cv::Mat& image, double sigma) {
  require(image.channels() == 1, "descriptor input must be single-channel");
  cv::Mat f;
  image.convertTo(f, CV_32F);
  if (sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return f;
}

void gradients(const cv::Mat& f, cv::Mat* gx, cv::Mat* gy) {
  cv::Sobel(f, *gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(f, *gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
}

cv::Mat stack_planes(const std::vector<cv::Mat>& planes) {
  const int H = planes[0].rows, W = planes[0].cols;
  cv::Mat field(H * static_cast<int>(planes.size()), W, CV_32F);
  for (size_t c = 0; c < planes.size(); ++c) planes[c].copyTo(field.rowRange(static_cast<int>(c) * H, static_cast<int>(c + 1) * H));
  return field;
}

// 4x4 cells of 4 px around the pixel (SIFT-like layout): cell centres at -6, -2, 2, 6.
std::vector<cv::Point> cell_grid_4x4() {
  std::vector<cv::Point> o;
  for (int cy : {-6, -2, 2, 6})
    for (int cx : {-6, -2, 2, 6}) o.emplace_back(cx, cy);
  return o;
}

// NGF's two channels, the normalised gradient field in doubled-angle form, pooled in `pool` boxes.
void ngf_planes_of_gradients(const cv::Mat& gx, const cv::Mat& gy, float ngf_eps, cv::Size pool, std::vector<cv::Mat>* planes) {
  const float eps2 = ngf_eps * ngf_eps;  // edge scale on the 0..255 gradient scale
  cv::Mat c2(gx.size(), CV_32F), s2(gx.size(), CV_32F);
  for (int y = 0; y < gx.rows; ++y) {
    const float* px = gx.ptr<float>(y);
    const float* py = gy.ptr<float>(y);
    float* pc = c2.ptr<float>(y);
    float* ps = s2.ptr<float>(y);
    for (int x = 0; x < gx.cols; ++x) {
      const float g2 = px[x] * px[x] + py[x] * py[x];
      const float inv = 1.0f / (g2 + eps2);
      pc[x] = (px[x] * px[x] - py[x] * py[x]) * inv;  // doubled angle: invariant to g -> -g
      ps[x] = 2.0f * px[x] * py[x] * inv;
    }
  }
  for (cv::Mat* p : {&c2, &s2}) {
    cv::boxFilter(*p, *p, CV_32F, pool, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
    planes->push_back(*p);
  }
}

void ngf_planes(const cv::Mat& f, float ngf_eps, cv::Size pool, std::vector<cv::Mat>* planes) {
  cv::Mat gx, gy;
  gradients(f, &gx, &gy);
  ngf_planes_of_gradients(gx, gy, ngf_eps, pool, planes);
}

}  // namespace

void DenseDescriptor::smoothed_gradients(const cv::Mat& image, cv::Mat* gx, cv::Mat* gy) {
  gradients(to_float_smoothed(image, 1.0), gx, gy);
}

DenseDescriptor::DenseDescriptor(const cv::Mat& image, float ngf_eps, float coarse_weight)
    : DenseDescriptor(image, ngf_eps, coarse_weight, cv::Mat(), cv::Mat()) {}

DenseDescriptor::DenseDescriptor(const cv::Mat& image, float ngf_eps, float coarse_weight, const cv::Mat& gx_sigma1,
                                 const cv::Mat& gy_sigma1) {
  require(image.channels() == 1, "descriptor input must be single-channel");
  const bool given = !gx_sigma1.empty();
  require(given == !gy_sigma1.empty() && (!given || (gx_sigma1.size() == image.size() && gy_sigma1.size() == image.size() &&
                                                     gx_sigma1.type() == CV_32F && gy_sigma1.type() == CV_32F)),
          "descriptor: precomputed gradients must be two CV_32F images of the image's size");
  cv::Mat gx1 = gx_sigma1, gy1 = gy_sigma1;
  if (gx1.empty()) smoothed_gradients(image, &gx1, &gy1);
  width_ = image.cols;
  height_ = image.rows;
  // The fine NGF, and beside it the same field at twice the scale: the coarse half sees the
  // shapes both modalities share around a fine edge that may be one modality's texture.
  std::vector<cv::Mat> planes;
  ngf_planes_of_gradients(gx1, gy1, ngf_eps, cv::Size(5, 5), &planes);  // slightly overlapping 4-px cells
  ngf_planes(to_float_smoothed(image, 2.0), ngf_eps, cv::Size(9, 9), &planes);
  planes[2] *= coarse_weight;
  planes[3] *= coarse_weight;
  // Mirroring keeps the cosine of the doubled angle and negates its sine (2 g_x g_y, g_x negated).
  mirror_sign_ = {1.f, -1.f, 1.f, -1.f};
  std::vector<cv::Point> coarse;
  for (const auto& o : cell_grid_4x4()) coarse.emplace_back(2 * o.x, 2 * o.y);
  struct ChannelGroup {
    std::vector<cv::Point> offsets;
    int channel_begin, channel_end;
  };
  const ChannelGroup groups[] = {{cell_grid_4x4(), 0, 2}, {coarse, 2, 4}};
  radius_ = 12 + 4 + 2;
  channels_ = static_cast<int>(planes.size());
  field_ = stack_planes(planes);
  const int plane_size = width_ * height_;
  for (const auto& g : groups)
    for (const auto& o : g.offsets)
      for (int c = g.channel_begin; c < g.channel_end; ++c) {
        elements_.push_back(c * plane_size + o.y * width_ + o.x);
        side_x_.push_back(o.x < 0 ? -1 : (o.x > 0 ? 1 : 0));
        side_y_.push_back(o.y < 0 ? -1 : (o.y > 0 ? 1 : 0));
      }
}

DenseDescriptor DenseDescriptor::mirrored() const {
  // The same offsets (the mirrored image's descriptor samples them too) over a new field: the
  // copy's cv::Mat would share this one's.
  DenseDescriptor m = *this;
  m.field_ = cv::Mat(field_.size(), CV_32F);
  const size_t plane = static_cast<size_t>(width_) * height_;
  for (int c = 0; c < channels_; ++c) {
    const float* src = field_.ptr<float>() + static_cast<size_t>(c) * plane;
    float* dst = m.field_.ptr<float>() + static_cast<size_t>(c) * plane;
    const float s = mirror_sign_[c];
    for (int y = 0; y < height_; ++y, src += width_, dst += width_)
      for (int x = 0; x < width_; ++x) dst[x] = s * src[width_ - 1 - x];
  }
  return m;
}

VTI_SIMD_CLONES float DenseDescriptor::extract(int x, int y, float* out) const {
  const float* base = field_.ptr<float>() + static_cast<size_t>(y) * width_ + x;
  const int n = size();
  for (int k = 0; k < n; ++k) out[k] = base[elements_[k]];
  return normalise(out);
}

VTI_SIMD_CLONES float DenseDescriptor::extract_subpixel(double x, int y, float* out) const {
  const int x0 = static_cast<int>(std::floor(x));
  const float a = static_cast<float>(x - x0);
  const float* base = field_.ptr<float>() + static_cast<size_t>(y) * width_ + x0;
  const int n = size();
  for (int k = 0; k < n; ++k) out[k] = (1 - a) * base[elements_[k]] + a * base[elements_[k] + 1];
  return normalise(out);
}

namespace {

// The descriptors of `count` pixels at once, element-major (element k of pixel j at
// out[k * stride + j], pixels [j0, j1) written): value(k, j) gathers element k of pixel j. The
// same arithmetic as DenseDescriptor::normalise(), pixel by pixel over the elements in order,
// with the pixels as the inner loop, so every value equals extract()'s bit for bit; the gather
// and the sum of squares share one pass.
template <class Value>
VTI_INLINE_INTO_CLONES void gather_normalised(int n, int stride, int j0, int j1, Value value, float* out, float* energy) {
  auto element = [&](int k) { return out + static_cast<size_t>(k) * stride; };
  std::fill(energy + j0, energy + j1, 0.f);
  for (int k = 0; k < n; ++k) {
    float* e = element(k);
    for (int j = j0; j < j1; ++j) {
      const float v = value(k, j);
      e[j] = v;
      energy[j] += v * v;
    }
  }
  std::vector<float> inv(stride, 0.f);
  for (int j = j0; j < j1; ++j) inv[j] = energy[j] <= 1e-12f ? 0.f : 1.0f / std::sqrt(energy[j]);
  for (int j = j0; j < j1; ++j)
    if (energy[j] <= 1e-12f) energy[j] = 0;
  for (int k = 0; k < n; ++k) {
    float* e = element(k);
    for (int j = j0; j < j1; ++j) e[j] *= inv[j];
  }
}

}  // namespace

VTI_SIMD_CLONES void DenseDescriptor::extract_row(int y, float* out, float* energy) const {
  const int n = size(), W = width_;
  if (y < radius_ || y >= height_ - radius_) {
    std::fill(out, out + static_cast<size_t>(n) * W, 0.f);
    std::fill(energy, energy + W, 0.f);
    return;
  }
  const int x0 = radius_, x1 = width_ - radius_;
  const float* base = field_.ptr<float>() + static_cast<size_t>(y) * W;
  for (int k = 0; k < n; ++k) {
    float* e = out + static_cast<size_t>(k) * W;
    std::fill(e, e + x0, 0.f);
    std::fill(e + x1, e + W, 0.f);
  }
  std::fill(energy, energy + x0, 0.f);
  std::fill(energy + x1, energy + W, 0.f);
  const int* elements = elements_.data();
  gather_normalised(n, W, x0, x1, [&](int k, int x) { return base[elements[k] + x]; }, out, energy);
}

VTI_SIMD_CLONES void DenseDescriptor::extract_subpixel_many(const double* xs, int count, int y, float* out, float* energy) const {
  const int n = size();
  std::vector<int> x0(count);
  std::vector<float> a(count);
  for (int j = 0; j < count; ++j) {
    x0[j] = static_cast<int>(std::floor(xs[j]));
    a[j] = static_cast<float>(xs[j] - x0[j]);
  }
  const float* base = field_.ptr<float>() + static_cast<size_t>(y) * width_;
  const int* elements = elements_.data();
  gather_normalised(
      n, count, 0, count,
      [&](int k, int j) {
        const float* b = base + elements[k] + x0[j];
        return (1 - a[j]) * b[0] + a[j] * b[1];
      },
      out, energy);
}

VTI_SIMD_CLONES float DenseDescriptor::normalise(float* out) const {
  const int n = size();
  float e = 0;
  for (int i = 0; i < n; ++i) e += out[i] * out[i];
  if (e <= 1e-12f) {
    for (int i = 0; i < n; ++i) out[i] = 0;
    return 0;
  }
  const float inv = 1.0f / std::sqrt(e);
  for (int i = 0; i < n; ++i) out[i] *= inv;
  return e;
}

}  // namespace vti::matching
