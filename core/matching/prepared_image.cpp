#include "core/matching/prepared_image.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::matching {

double estimate_noise_sigma(const cv::Mat& img, const cv::Mat& valid) {
  require(img.type() == CV_8UC1, "estimate_noise_sigma expects CV_8UC1");
  // Immerkaer (1996): the mask (1 -2 1; -2 4 -2; 1 -2 1) is the difference of two Laplacians,
  // zero on constant and linear intensity; on i.i.d. noise of sigma its response has standard
  // deviation 6 sigma. On 8-bit pixels the response is an integer in [-4080, 4080], so a
  // histogram of its magnitude gives the median exactly, without sorting the pixels.
  cv::Mat ok;
  if (!valid.empty()) cv::erode(valid, ok, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<uint32_t> hist(16 * 255 + 1, 0);
  size_t count = 0;
  for (int y = 1; y < img.rows - 1; ++y) {
    const uint8_t* a = img.ptr<uint8_t>(y - 1);
    const uint8_t* b = img.ptr<uint8_t>(y);
    const uint8_t* c = img.ptr<uint8_t>(y + 1);
    const uint8_t* m = ok.empty() ? nullptr : ok.ptr<uint8_t>(y);
    for (int x = 1; x < img.cols - 1; ++x) {
      if (m && !m[x]) continue;
      const int r = (a[x - 1] + a[x + 1] + c[x - 1] + c[x + 1]) - 2 * (a[x] + c[x] + b[x - 1] + b[x + 1]) + 4 * b[x];
      ++hist[std::abs(r)];
      ++count;
    }
  }
  if (count == 0) return 0.0;
  // The element of rank count/2 (0-based), as std::nth_element would place it.
  size_t seen = 0;
  int median = 0;
  while (seen + hist[median] <= count / 2) seen += hist[median++];
  // Median of |N(0, s)| = 0.6745 s: robust to the minority of pixels that sit on edges.
  return median / (0.6745 * 6.0);
}

cv::Mat integral_of_mask(const cv::Mat& mask) {
  cv::Mat i;
  cv::integral(mask / 255, i, CV_32S);
  return i;
}

namespace {

// The descriptors of levels 1..levels of the image's pyramid, with `p`'s descriptor settings.
std::vector<std::shared_ptr<const DenseDescriptor>> coarse_descriptors(const cv::Mat& image, const PreparedImage& p, int levels) {
  std::vector<std::shared_ptr<const DenseDescriptor>> out;
  cv::Mat level = image;
  for (int l = 1; l <= levels; ++l) {
    cv::Mat down;
    cv::pyrDown(level, down);
    level = down;
    out.push_back(std::make_shared<const DenseDescriptor>(level, static_cast<float>(p.ngf_eps), static_cast<float>(p.ngf2_coarse_weight)));
  }
  return out;
}

}  // namespace

PreparedImage prepare_image(const cv::Mat& image, const cv::Mat& valid, const CpuMatcherOptions& opt) {
  require(image.type() == CV_8UC1, "match_rectified expects CV_8UC1 images");
  PreparedImage p;
  p.image = image;
  p.valid = valid;
  p.ngf_eps = opt.ngf_eps;
  p.ngf2_coarse_weight = opt.ngf2_coarse_weight;
  // The sigma-1 gradients rank the candidates and check the centre edge; the descriptor's fine
  // half is built from the same ones.
  DenseDescriptor::smoothed_gradients(image, &p.gx, &p.gy);
  p.descriptor = std::make_shared<const DenseDescriptor>(image, static_cast<float>(opt.ngf_eps), static_cast<float>(opt.ngf2_coarse_weight),
                                                         p.gx, p.gy);
  // Pixels whose whole descriptor window (plus the gradient/blur support) has image content.
  if (valid.empty()) {
    p.inner = cv::Mat(image.size(), CV_8U, cv::Scalar(255));
  } else {
    require(valid.size() == image.size() && valid.type() == CV_8U, "validity mask must be CV_8U of the image size");
    const int k = 2 * (p.descriptor->radius() + 3) + 1;
    cv::erode(valid, p.inner, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
              cv::Scalar(0));
  }
  // The image's own pixel noise (grey levels), for the noise-relative floors and the trace.
  p.noise_sigma = estimate_noise_sigma(image, p.inner);
  if (opt.coarse_tolerance_px > 0) p.coarse = coarse_descriptors(image, p, std::max(1, opt.coarse_levels));
  if (opt.max_clipped_fraction < 1.0) {
    p.clipped_level = opt.clip_level;
    p.clipped_integral = integral_of_mask(image >= opt.clip_level);
  }
  return p;
}

PreparedImage PreparedImage::mirrored() const {
  // The noise estimate's mask and median are mirror-symmetric and exact on 8-bit pixels: it
  // carries over. Every image gets a new buffer (a copied cv::Mat header shares this one's
  // pixels, which cv::flip would overwrite).
  PreparedImage m = *this;
  for (cv::Mat* a : {&m.image, &m.valid, &m.inner, &m.gx, &m.gy}) a->release();
  cv::flip(image, m.image, 1);
  if (!valid.empty()) cv::flip(valid, m.valid, 1);
  cv::flip(inner, m.inner, 1);  // the erosion's square is symmetric: flipping commutes with it
  cv::flip(gx, m.gx, 1);
  m.gx = -m.gx;
  cv::flip(gy, m.gy, 1);
  m.descriptor = std::make_shared<const DenseDescriptor>(descriptor->mirrored());
  // Built anew from the mirrored image: pyrDown commutes with the mirror only on odd widths.
  if (!coarse.empty()) m.coarse = coarse_descriptors(m.image, m, static_cast<int>(coarse.size()));
  if (!clipped_integral.empty()) m.clipped_integral = integral_of_mask(m.image >= clipped_level);  // not a flip of the integral
  return m;
}

namespace {

// The candidate floor of a side's image. An RGB edge only a few noise sigmas strong is as likely
// the sensor's noise as the scene (dark RGB): its floor follows the image's own noise level.
float candidate_floor(const PreparedImage& left, const CpuMatcherOptions& opt, SearchSide side) {
  if (side == SearchSide::kTir) return static_cast<float>(opt.tir_candidate_gradient);
  return static_cast<float>(opt.noise_snr_rgb > 0 ? std::max(opt.min_gradient, opt.noise_snr_rgb * left.noise_sigma) : opt.min_gradient);
}

}  // namespace

std::vector<cv::Point> select_candidates(const PreparedImage& left, const CpuMatcherOptions& opt, SearchSide side) {
  // The strongest ranked gradient per grid cell: coverage over the whole image.
  const int c = side == SearchSide::kTir && opt.tir_grid_cell_px > 0 ? opt.tir_grid_cell_px : opt.grid_cell_px;
  const int W = left.image.cols, H = left.image.rows, r = left.descriptor->radius();
  cv::Mat mag(left.image.size(), CV_32F);
  for (int y = 0; y < H; ++y) {
    const float* px = left.gx.ptr<float>(y);
    const float* py = left.gy.ptr<float>(y);
    float* m = mag.ptr<float>(y);
    for (int x = 0; x < W; ++x) m[x] = ranked_gradient(px[x], py[x]);
  }
  const float floor_ = candidate_floor(left, opt, side);
  std::vector<cv::Point> cand;
  for (int y0 = r; y0 < H - r; y0 += c)
    for (int x0 = r; x0 < W - r; x0 += c) {
      float best = floor_;
      cv::Point p(-1, -1);
      for (int y = y0; y < std::min(y0 + c, H - r); ++y) {
        const float* m = mag.ptr<float>(y);
        const uint8_t* ok = left.inner.ptr<uint8_t>(y);
        for (int x = x0; x < std::min(x0 + c, W - r); ++x)
          if (m[x] >= best && ok[x]) { best = m[x]; p = {x, y}; }
      }
      if (p.x >= 0) cand.push_back(p);
    }
  std::sort(cand.begin(), cand.end(), [](const cv::Point& a, const cv::Point& b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
  return cand;
}

}  // namespace vti::matching
