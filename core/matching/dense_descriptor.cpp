#include "core/matching/dense_descriptor.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/common/simd_clones.hpp"

namespace vti::matching {

namespace {
constexpr DescriptorKind kAllKinds[] = {DescriptorKind::kGoh, DescriptorKind::kNgf, DescriptorKind::kNgf2, DescriptorKind::kLss,
                                        DescriptorKind::kDasc};
}  // namespace

const std::vector<std::string>& descriptor_kind_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (DescriptorKind k : kAllKinds) v.push_back(descriptor_kind_name(k));
    return v;
  }();
  return names;
}

DescriptorKind parse_descriptor_kind(const std::string& name) {
  for (DescriptorKind k : kAllKinds)
    if (descriptor_kind_name(k) == name) return k;
  std::string known;
  for (const auto& n : descriptor_kind_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown descriptor '" + name + "' (known: " + known + ")", {"", 0, "descriptor"});
}

std::string descriptor_kind_name(DescriptorKind k) {
  switch (k) {
    case DescriptorKind::kGoh: return "goh";
    case DescriptorKind::kNgf: return "ngf";
    case DescriptorKind::kLss: return "lss";
    case DescriptorKind::kDasc: return "dasc";
    case DescriptorKind::kNgf2: return "ngf2";
  }
  return "?";
}

namespace {

cv::Mat to_float_smoothed(const cv::Mat& image, double sigma) {
  require(image.channels() == 1, "descriptor input must be single-channel");
  cv::Mat f;
  image.convertTo(f, CV_32F);
  if (sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return f;
}

// atan2 to about 0.01 rad, several times faster than std::atan2 (orientation binning only).
inline float fast_atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx < 1e-30f) return 0.f;
  const float a = mn / mx, s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0) r = 3.14159274f - r;
  return y < 0 ? -r : r;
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

// NGF's channels under mirroring: the cosine of the doubled angle keeps its sign, the sine
// (2 g_x g_y, with g_x negated) changes it. Appends one (cos, sin) pair.
void ngf_mirror(std::vector<int>* channel, std::vector<float>* sign) {
  sign->resize(channel->size(), 1.f);
  const int c = static_cast<int>(channel->size());
  channel->insert(channel->end(), {c, c + 1});
  sign->insert(sign->end(), {1.f, -1.f});
}

// Index of `a` (or else `b`) in `offsets`.
int index_of(const std::vector<cv::Point>& offsets, cv::Point a, cv::Point b) {
  for (const cv::Point& q : {a, b})
    for (size_t i = 0; i < offsets.size(); ++i)
      if (offsets[i] == q) return static_cast<int>(i);
  throw Error("descriptor: no mirror offset for (" + std::to_string(a.x) + ", " + std::to_string(a.y) + ")");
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

// DASC's self-correlation channels (Kim et al. 2015), with box instead of edge-aware patch
// weights: channel k at q is the normalised cross-correlation of the 5x5 patches centred at
// q - h_k and q + h_k of the same image. An affine change of intensity, a negative gain (polarity
// flip) included, leaves every channel unchanged; the variance floor makes featureless patches
// correlate with nothing (0) instead of with their noise.
constexpr int kDascPatchRadius = 2;
constexpr int kDascMaxHalfOffset = 4;
const std::vector<cv::Point> kDascHalfOffsets = {{2, 0}, {0, 2}, {2, 2}, {2, -2}, {4, 0}, {0, 4}, {3, 3}, {3, -3}};
void dasc_planes(const cv::Mat& f, std::vector<cv::Mat>* planes) {
  const cv::Size patch(2 * kDascPatchRadius + 1, 2 * kDascPatchRadius + 1);
  const float var_floor = 4.0f;  // grey levels^2: below it a patch counts as flat
  const int pad = kDascMaxHalfOffset;
  cv::Mat mean, mean_sq, var;
  cv::boxFilter(f, mean, CV_32F, patch, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(f.mul(f), mean_sq, CV_32F, patch, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  var = mean_sq - mean.mul(mean);
  cv::max(var, var_floor, var);
  cv::Mat fp, mp, vp;
  cv::copyMakeBorder(f, fp, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(mean, mp, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(var, vp, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  for (const cv::Point& h : kDascHalfOffsets) {
    const cv::Rect minus(pad - h.x, pad - h.y, f.cols, f.rows), plus(pad + h.x, pad + h.y, f.cols, f.rows);
    cv::Mat cross;
    cv::boxFilter(fp(minus).mul(fp(plus)), cross, CV_32F, patch, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
    cv::Mat ncc = cross - mp(minus).mul(mp(plus));
    cv::Mat norm;
    cv::sqrt(vp(minus).mul(vp(plus)), norm);
    cv::divide(ncc, norm, ncc);
    planes->push_back(ncc);
  }
}

}  // namespace

void DenseDescriptor::smoothed_gradients(const cv::Mat& image, cv::Mat* gx, cv::Mat* gy) {
  gradients(to_float_smoothed(image, 1.0), gx, gy);
}

DenseDescriptor::DenseDescriptor(const cv::Mat& image, DescriptorKind kind, float ngf_eps, float coarse_weight)
    : DenseDescriptor(image, kind, ngf_eps, coarse_weight, cv::Mat(), cv::Mat()) {}

DenseDescriptor::DenseDescriptor(const cv::Mat& image, DescriptorKind kind, float ngf_eps, float coarse_weight, const cv::Mat& gx_sigma1,
                                 const cv::Mat& gy_sigma1) {
  require(image.channels() == 1, "descriptor input must be single-channel");
  const bool given = !gx_sigma1.empty();
  require(given == !gy_sigma1.empty() && (!given || (gx_sigma1.size() == image.size() && gy_sigma1.size() == image.size() &&
                                                     gx_sigma1.type() == CV_32F && gy_sigma1.type() == CV_32F)),
          "descriptor: precomputed gradients must be two CV_32F images of the image's size");
  // The sigma-1 gradients: given, or computed here when the kind needs them.
  cv::Mat gx1 = gx_sigma1, gy1 = gy_sigma1;
  auto sigma1_gradients = [&] {
    if (gx1.empty()) smoothed_gradients(image, &gx1, &gy1);
  };
  width_ = image.cols;
  height_ = image.rows;
  std::vector<cv::Point> offsets;
  std::vector<cv::Mat> planes;
  struct ChannelGroup {
    std::vector<cv::Point> offsets;
    int channel_begin, channel_end;
  };
  std::vector<ChannelGroup> groups;
  const cv::Size pool(5, 5);  // cell pooling window (slightly overlapping 4-px cells)

  if (kind == DescriptorKind::kGoh) {
    const int bins = 8;
    sigma1_gradients();
    const cv::Mat &gx = gx1, &gy = gy1;
    // One interleaved 8-channel image, pooled by a single multi-channel box filter.
    cv::Mat hist = cv::Mat::zeros(image.size(), CV_32FC(bins));
    for (int y = 0; y < image.rows; ++y) {
      const float* px = gx.ptr<float>(y);
      const float* py = gy.ptr<float>(y);
      float* h = hist.ptr<float>(y);
      for (int x = 0; x < image.cols; ++x) {
        const float m = std::sqrt(px[x] * px[x] + py[x] * py[x]);
        if (m < 1e-3f) continue;
        // Orientation modulo pi = half the angle of the doubled vector; a polarity flip
        // (g -> -g) leaves the doubled vector unchanged.
        const float t2 = fast_atan2(2.f * px[x] * py[x], px[x] * px[x] - py[x] * py[x]);  // (-pi, pi]
        const float pos = (t2 + static_cast<float>(M_PI)) / static_cast<float>(2 * M_PI) * bins - 0.5f;
        const int b0 = static_cast<int>(std::floor(pos));
        const float w1 = pos - b0;
        h[x * bins + (b0 + bins) % bins] += (1 - w1) * m;
        h[x * bins + (b0 + 1 + bins) % bins] += w1 * m;
      }
    }
    cv::boxFilter(hist, hist, CV_32F, pool, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
    cv::split(hist, planes);
    // Mirroring negates the doubled angle: bin b (centred at -pi + (b + 1/2) pi/4) becomes 7 - b.
    for (int b = 0; b < bins; ++b) mirror_channel_.push_back(bins - 1 - b);
    offsets = cell_grid_4x4();
    radius_ = 6 + 2 + 2;
  } else if (kind == DescriptorKind::kNgf) {
    sigma1_gradients();
    ngf_planes_of_gradients(gx1, gy1, ngf_eps, pool, &planes);
    ngf_mirror(&mirror_channel_, &mirror_sign_);
    offsets = cell_grid_4x4();
    radius_ = 6 + 2 + 2;
  } else if (kind == DescriptorKind::kNgf2) {
    // The fine NGF, and beside it the same field at twice the scale (gradients of a sigma-2
    // image, 9-px cells 8 px apart): the coarse half sees the shapes both modalities share
    // around a fine edge that may be one modality's texture. `coarse_weight` scales it against
    // the fine half (README: 0.7 keeps matches on the real LLVIP pairs, but more wrong ones on
    // the generated sequences than 1).
    sigma1_gradients();
    ngf_planes_of_gradients(gx1, gy1, ngf_eps, pool, &planes);
    ngf_planes(to_float_smoothed(image, 2.0), ngf_eps, cv::Size(9, 9), &planes);
    planes[2] *= coarse_weight;
    planes[3] *= coarse_weight;
    ngf_mirror(&mirror_channel_, &mirror_sign_);
    ngf_mirror(&mirror_channel_, &mirror_sign_);
    std::vector<cv::Point> coarse;
    for (const auto& o : cell_grid_4x4()) coarse.emplace_back(2 * o.x, 2 * o.y);
    groups = {{cell_grid_4x4(), 0, 2}, {coarse, 2, 4}};
    radius_ = 12 + 4 + 2;
  } else if (kind == DescriptorKind::kDasc) {
    dasc_planes(to_float_smoothed(image, 1.0), &planes);
    // Channel h compares the patches at -h and +h: mirrored, h = (x, y) becomes (-x, y), the
    // same pair as (x, -y).
    for (const cv::Point& h : kDascHalfOffsets) mirror_channel_.push_back(index_of(kDascHalfOffsets, {h.x, -h.y}, {-h.x, h.y}));
    offsets = cell_grid_4x4();
    radius_ = 6 + kDascMaxHalfOffset + kDascPatchRadius + 1;
    zero_mean_ = true;
  } else {
    cv::Mat f = to_float_smoothed(image, 1.0);
    // 16 self-similarity offsets on two rings (radius 3 and 6, 8 directions each).
    std::vector<cv::Point> ss;
    for (int r : {3, 6})
      for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4.0 + (r == 6 ? M_PI / 8.0 : 0.0);
        ss.emplace_back(static_cast<int>(std::lround(r * std::cos(a))), static_cast<int>(std::lround(r * std::sin(a))));
      }
    const int pad = 6;
    cv::Mat padded;
    cv::copyMakeBorder(f, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
    cv::Mat sum = cv::Mat::zeros(f.size(), CV_32F);
    for (const auto& o : ss) {
      cv::Mat shifted = padded(cv::Rect(pad + o.x, pad + o.y, f.cols, f.rows));
      cv::Mat d = f - shifted;
      cv::Mat d2 = d.mul(d);
      cv::boxFilter(d2, d2, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
      planes.push_back(d2);
      sum += d2;
    }
    // Channel o compares the pixel with its neighbour at o: mirrored, o = (x, y) becomes (-x, y).
    for (const cv::Point& o : ss) mirror_channel_.push_back(index_of(ss, {-o.x, o.y}, {-o.x, o.y}));
    // v(p): the mean self-dissimilarity, floored by a noise level, so the descriptor is
    // invariant to local contrast as well as to polarity.
    const float noise = 4.0f;
    cv::Mat v = sum / static_cast<double>(ss.size());
    cv::max(v, noise, v);
    for (auto& p : planes) {
      cv::divide(p, v, p);
      p = -p;
      cv::exp(p, p);
    }
    for (int cy : {-4, 0, 4})
      for (int cx : {-4, 0, 4}) offsets.emplace_back(cx, cy);
    radius_ = 4 + 6 + 1 + 1;
    zero_mean_ = true;
  }
  channels_ = static_cast<int>(planes.size());
  require(static_cast<int>(mirror_channel_.size()) == channels_, "descriptor: a mirror channel per channel");
  mirror_sign_.resize(channels_, 1.f);  // the kinds that set no signs keep every channel's sign
  field_ = stack_planes(planes);
  const int plane_size = width_ * height_;
  // Every channel at every offset, unless the kind sampled its channel groups on grids of their own.
  if (groups.empty()) groups.push_back({offsets, 0, channels_});
  for (const auto& g : groups)
    for (const auto& o : g.offsets)
      for (int c = g.channel_begin; c < g.channel_end; ++c) {
        elements_.push_back(c * plane_size + o.y * width_ + o.x);
        side_x_.push_back(o.x < 0 ? -1 : (o.x > 0 ? 1 : 0));
        side_y_.push_back(o.y < 0 ? -1 : (o.y > 0 ? 1 : 0));
      }
  // SIFT-style clipping only for the histogram kind: one dominant edge should not own the vector.
  clip_ = kind == DescriptorKind::kGoh ? 0.2f : 0.0f;
}

DenseDescriptor DenseDescriptor::mirrored() const {
  // The same offsets (the mirrored image's descriptor samples them too) over a new field: the
  // copy's cv::Mat would share this one's.
  DenseDescriptor m = *this;
  m.field_ = cv::Mat(field_.size(), CV_32F);
  const size_t plane = static_cast<size_t>(width_) * height_;
  for (int c = 0; c < channels_; ++c) {
    const float* src = field_.ptr<float>() + static_cast<size_t>(mirror_channel_[c]) * plane;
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
// and the first sum share one pass.
template <class Value>
VTI_INLINE_INTO_CLONES void gather_normalised(int n, int stride, int j0, int j1, bool zero_mean, float clip, Value value, float* out, float* energy) {
  auto element = [&](int k) { return out + static_cast<size_t>(k) * stride; };
  std::fill(energy + j0, energy + j1, 0.f);
  std::vector<float> acc(stride, 0.f);
  for (int k = 0; k < n; ++k) {
    float* e = element(k);
    if (zero_mean) {
      for (int j = j0; j < j1; ++j) acc[j] += (e[j] = value(k, j));
    } else {
      for (int j = j0; j < j1; ++j) {
        const float v = value(k, j);
        e[j] = v;
        energy[j] += v * v;
      }
    }
  }
  if (zero_mean) {
    for (int j = j0; j < j1; ++j) acc[j] /= n;
    for (int k = 0; k < n; ++k) {
      float* e = element(k);
      for (int j = j0; j < j1; ++j) {
        e[j] -= acc[j];
        energy[j] += e[j] * e[j];
      }
    }
  }
  for (int j = j0; j < j1; ++j) acc[j] = energy[j] <= 1e-12f ? 0.f : 1.0f / std::sqrt(energy[j]);
  for (int j = j0; j < j1; ++j)
    if (energy[j] <= 1e-12f) energy[j] = 0;
  if (clip > 0) {
    std::vector<float> e2(stride, 0.f);
    for (int k = 0; k < n; ++k) {
      float* e = element(k);
      for (int j = j0; j < j1; ++j) {
        const float v = std::min(e[j] * acc[j], clip);
        e[j] = v;
        e2[j] += v * v;
      }
    }
    for (int j = j0; j < j1; ++j) acc[j] = energy[j] > 0 ? 1.0f / std::sqrt(std::max(e2[j], 1e-12f)) : 0.f;
  }
  for (int k = 0; k < n; ++k) {
    float* e = element(k);
    for (int j = j0; j < j1; ++j) e[j] *= acc[j];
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
  gather_normalised(n, W, x0, x1, zero_mean_, clip_, [&](int k, int x) { return base[elements[k] + x]; }, out, energy);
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
      n, count, 0, count, zero_mean_, clip_,
      [&](int k, int j) {
        const float* b = base + elements[k] + x0[j];
        return (1 - a[j]) * b[0] + a[j] * b[1];
      },
      out, energy);
}

VTI_SIMD_CLONES float DenseDescriptor::normalise(float* out) const {
  const int n = size();
  if (zero_mean_) {
    float mean = 0;
    for (int i = 0; i < n; ++i) mean += out[i];
    mean /= n;
    for (int i = 0; i < n; ++i) out[i] -= mean;
  }
  float e = 0;
  for (int i = 0; i < n; ++i) e += out[i] * out[i];
  if (e <= 1e-12f) {
    for (int i = 0; i < n; ++i) out[i] = 0;
    return 0;
  }
  float inv = 1.0f / std::sqrt(e);
  for (int i = 0; i < n; ++i) out[i] *= inv;
  if (clip_ > 0) {
    float e2 = 0;
    for (int i = 0; i < n; ++i) {
      out[i] = std::min(out[i], clip_);
      e2 += out[i] * out[i];
    }
    inv = 1.0f / std::sqrt(std::max(e2, 1e-12f));
    for (int i = 0; i < n; ++i) out[i] *= inv;
  }
  return e;
}

}  // namespace vti::matching
