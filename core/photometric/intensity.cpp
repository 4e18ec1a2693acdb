#include "core/photometric/intensity.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/common/error.hpp"

namespace vti::photometric {

double percentile_u16(const cv::Mat& img, double pct, int bit_depth) {
  require(img.type() == CV_16UC1, "percentile_u16 expects CV_16UC1");
  const int bins = 1 << std::clamp(bit_depth, 8, 16);
  std::vector<uint32_t> hist(bins, 0);
  for (int y = 0; y < img.rows; ++y) {
    const uint16_t* r = img.ptr<uint16_t>(y);
    for (int x = 0; x < img.cols; ++x) ++hist[std::min<int>(r[x], bins - 1)];
  }
  const double target = pct / 100.0 * static_cast<double>(img.total());
  double acc = 0;
  for (int i = 0; i < bins; ++i) {
    acc += hist[i];
    if (acc >= target) return i;
  }
  return bins - 1;
}

namespace {
// Masked to the sensor's bit depth (FLIR Mono16 carries flags in the top bits).
cv::Mat masked_counts(const cv::Mat& raw, int bit_depth) {
  if (bit_depth >= 16) return raw;
  cv::Mat counts;
  cv::bitwise_and(raw, cv::Scalar((1 << bit_depth) - 1), counts);
  return counts;
}

IntensityWindow stretch(const cv::Mat& counts, int bit_depth, const IntensityOptions& o) {
  const double lo = percentile_u16(counts, o.tir_low_percentile, bit_depth);
  double hi = percentile_u16(counts, o.tir_high_percentile, bit_depth);
  hi = std::max(hi, lo + o.tir_min_span);
  return {lo, 255.0 / (hi - lo)};
}
}  // namespace

cv::Mat to_intensity(const cv::Mat& raw, Modality modality, int bit_depth, const IntensityOptions& o,
                     const IntensityWindow& window) {
  require(!raw.empty(), "to_intensity: empty image");
  cv::Mat out;
  if (raw.depth() == CV_8U) {
    cv::Mat grey;
    if (raw.channels() == 3) cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
    else if (raw.channels() == 4) cv::cvtColor(raw, grey, cv::COLOR_BGRA2GRAY);
    else grey = raw;
    grey.convertTo(out, CV_32F);
    return out;
  }
  require(raw.depth() == CV_16U && raw.channels() == 1, "to_intensity: expected 8-bit or 16-bit single-channel image");
  if (modality != Modality::kThermal) {
    // A 16-bit RGB camera: scale its bit depth down to 0..255.
    raw.convertTo(out, CV_32F, 255.0 / ((1 << bit_depth) - 1));
    return out;
  }
  const cv::Mat counts = masked_counts(raw, bit_depth);
  const IntensityWindow w = window.set() ? window : stretch(counts, bit_depth, o);
  counts.convertTo(out, CV_32F, w.scale, -w.lo * w.scale);
  return out;
}

IntensityWindow thermal_window(const cv::Mat& raw, int bit_depth, const IntensityOptions& o) {
  require(raw.depth() == CV_16U && raw.channels() == 1, "thermal_window: expected a 16-bit single-channel image");
  return stretch(masked_counts(raw, bit_depth), bit_depth, o);
}

}  // namespace vti::photometric
