#include "baselines_adapters/common/tir_rescale.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"

namespace vti::baselines {

TirWindow compute_tir_window(const io::Dataset& ds, const std::vector<std::string>& labels,
                             const TirRescaleOptions& options) {
  std::vector<uint64_t> hist(65536, 0);
  uint64_t total = 0;
  TirWindow w;
  for (const auto& label : labels) {
    const auto& frames = ds.frames(label);
    if (frames.empty()) continue;
    const size_t n = std::min<size_t>(frames.size(), static_cast<size_t>(std::max(1, options.sample_frames)));
    for (size_t k = 0; k < n; ++k) {
      // Evenly spaced, including the first and last frame.
      const size_t idx = (n == 1) ? 0 : k * (frames.size() - 1) / (n - 1);
      cv::Mat img = io::read_image(frames[idx].path);
      if (img.channels() != 1) throw Error("TIR image must be single-channel", {frames[idx].path});
      if (img.depth() == CV_8U) img.convertTo(img, CV_16U);
      for (int r = 0; r < img.rows; ++r) {
        const uint16_t* row = img.ptr<uint16_t>(r);
        for (int c = 0; c < img.cols; ++c) ++hist[row[c]];
      }
      total += static_cast<uint64_t>(img.total());
      ++w.frames_sampled;
    }
  }
  require(total > 0, "no TIR frames to compute the 8-bit window from", {ds.root()});
  auto percentile = [&](double p) {
    const uint64_t target = static_cast<uint64_t>(std::ceil(p / 100.0 * static_cast<double>(total)));
    uint64_t acc = 0;
    for (size_t v = 0; v < hist.size(); ++v) {
      acc += hist[v];
      if (acc >= std::max<uint64_t>(target, 1)) return static_cast<double>(v);
    }
    return 65535.0;
  };
  w.lo = percentile(options.low_percentile);
  w.hi = percentile(options.high_percentile);
  if (w.hi <= w.lo) w.hi = w.lo + 1.0;  // flat scene: keep the mapping defined
  return w;
}

cv::Mat rescale_tir(const cv::Mat& raw, const TirWindow& window) {
  require(raw.channels() == 1, "TIR image must be single-channel");
  cv::Mat f;
  raw.convertTo(f, CV_64F);
  cv::Mat out;
  const double scale = 255.0 / (window.hi - window.lo);
  // convertTo saturates and rounds, which is exactly the documented clamp(round(.)).
  f.convertTo(out, CV_8U, scale, -window.lo * scale);
  return out;
}

}  // namespace vti::baselines
