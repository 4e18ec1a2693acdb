#pragma once
// NUC / freeze detection for a thermal stream. During a non-uniformity correction a FLIR
// A65-class camera repeats its last frame (~0.5 s) or pauses the stream (up to ~1.5 s). The
// estimator must build no TIR residuals from such frames; the sequence's frozen.csv is ground
// truth only, so the detector looks at the pixels and the stamps:
//   frozen: the frame is identical or near-identical to the previous one (real sensor noise
//           alone makes consecutive raw frames differ by several counts on average);
//   gap:    the time since the previous frame exceeds gap_factor frame periods.
#include <cstdint>
#include <deque>
#include <opencv2/core.hpp>

namespace vti::thermal {

struct FreezeDetectorOptions {
  int64_t frame_period_ns = 40'000'000;  ///< nominal period (25 Hz); 0 = median of recent stamps
  double gap_factor = 1.5;               ///< gap when dt > gap_factor * period
  double max_mean_abs_diff = 0.5;        ///< frozen when mean |I_k - I_k-1| <= this (raw counts)
  int sample_stride = 2;                 ///< compare every n-th pixel in x and y (speed)

  template <class V>
  void visit(V& v) {
    v.field("frame_period_ns", frame_period_ns, "nominal frame period in ns (0: median of recent stamps)",
            int64_t{0}, int64_t{10'000'000'000});
    v.field("gap_factor", gap_factor, "a stamp gap larger than this many periods is a gap", 1.0, 100.0);
    v.field("max_mean_abs_diff", max_mean_abs_diff,
            "mean absolute difference to the previous frame (raw counts) at or below which it is frozen", 0.0,
            1000.0);
    v.field("sample_stride", sample_stride, "pixel stride of the comparison", 1, 16);
  }
};

struct FreezeStatus {
  bool frozen = false;         ///< repeats the previous frame
  bool gap = false;            ///< stamps jumped by more than gap_factor periods
  double mean_abs_diff = -1;   ///< to the previous frame (raw counts); -1 for the first frame
  int64_t dt_ns = 0;           ///< since the previous frame; 0 for the first frame
  int frozen_run = 0;          ///< consecutive frozen frames ending here
  bool usable() const { return !frozen; }
};

class FreezeDetector {
 public:
  explicit FreezeDetector(const FreezeDetectorOptions& options = {});
  /// Feed frames in time order (single-channel, any depth). Throws on non-increasing stamps.
  FreezeStatus update(int64_t t_ns, const cv::Mat& raw);
  void reset();

 private:
  int64_t period_ns() const;
  FreezeDetectorOptions options_;
  cv::Mat previous_;
  int64_t previous_t_ns_ = 0;
  bool has_previous_ = false;
  int frozen_run_ = 0;
  std::deque<int64_t> recent_dt_;
};

/// Mean absolute difference of two same-size single-channel images on a pixel stride.
double mean_abs_difference(const cv::Mat& a, const cv::Mat& b, int stride = 1);

}  // namespace vti::thermal
