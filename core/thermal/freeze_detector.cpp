#include "core/thermal/freeze_detector.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/error.hpp"

namespace vti::thermal {

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b, int stride) {
  require(a.size() == b.size() && a.type() == b.type() && a.channels() == 1,
          "mean_abs_difference: images differ in size or type");
  cv::Mat fa, fb;
  a.convertTo(fa, CV_32F);
  b.convertTo(fb, CV_32F);
  double sum = 0;
  size_t n = 0;
  for (int y = 0; y < fa.rows; y += stride) {
    const float* p = fa.ptr<float>(y);
    const float* q = fb.ptr<float>(y);
    for (int x = 0; x < fa.cols; x += stride, ++n) sum += std::abs(p[x] - q[x]);
  }
  return n ? sum / n : 0.0;
}

FreezeDetector::FreezeDetector(const FreezeDetectorOptions& options) : options_(options) {
  require(options.sample_stride >= 1, "sample_stride must be >= 1", {"", 0, "sample_stride"});
}

void FreezeDetector::reset() {
  previous_.release();
  has_previous_ = false;
  frozen_run_ = 0;
  recent_dt_.clear();
}

int64_t FreezeDetector::period_ns() const {
  if (options_.frame_period_ns > 0) return options_.frame_period_ns;
  if (recent_dt_.empty()) return 0;
  std::vector<int64_t> v(recent_dt_.begin(), recent_dt_.end());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

FreezeStatus FreezeDetector::update(int64_t t_ns, const cv::Mat& raw) {
  require(!raw.empty() && raw.channels() == 1, "FreezeDetector expects a single-channel image");
  FreezeStatus s;
  if (has_previous_) {
    require(t_ns > previous_t_ns_, "FreezeDetector: stamps must increase (got " + std::to_string(t_ns) +
                                       " after " + std::to_string(previous_t_ns_) + ")");
    s.dt_ns = t_ns - previous_t_ns_;
    const int64_t period = period_ns();
    s.gap = period > 0 && static_cast<double>(s.dt_ns) > options_.gap_factor * static_cast<double>(period);
    if (raw.size() == previous_.size() && raw.type() == previous_.type()) {
      s.mean_abs_diff = mean_abs_difference(raw, previous_, options_.sample_stride);
      s.frozen = s.mean_abs_diff <= options_.max_mean_abs_diff;
    }
    // Only regular intervals teach the period, so a NUC pause does not stretch it.
    if (!s.gap) {
      recent_dt_.push_back(s.dt_ns);
      if (recent_dt_.size() > 15) recent_dt_.pop_front();
    }
  }
  frozen_run_ = s.frozen ? frozen_run_ + 1 : 0;
  s.frozen_run = frozen_run_;
  // Keep comparing against the frozen image itself: the freeze ends when the picture moves.
  previous_ = raw.clone();
  previous_t_ns_ = t_ns;
  has_previous_ = true;
  return s;
}

}  // namespace vti::thermal
