#include "eval/matching/mutual_information.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"

namespace vti::matching {

namespace {
cv::Mat quantise(const cv::Mat& img, int bins) {
  require(img.type() == CV_8UC1, "mutual information needs 8-bit grey images");
  cv::Mat eq, q, lut(1, 256, CV_8U);
  cv::equalizeHist(img, eq);
  for (int i = 0; i < 256; ++i) lut.at<uint8_t>(i) = static_cast<uint8_t>(i * bins / 256);  // equal-width levels
  cv::LUT(eq, lut, q);
  return q;
}
}  // namespace

WindowMutualInformation::WindowMutualInformation(const cv::Mat& left, const cv::Mat& right, const MutualInformationOptions& o)
    : q_left_(quantise(left, o.bins)), q_right_(quantise(right, o.bins)), o_(o) {
  require(o.radius >= 1 && o.bins >= 2 && o.bins <= 256, "mutual information: radius >= 1 and 2 <= bins <= 256");
  const int area = (2 * o.radius + 1) * (2 * o.radius + 1);
  n_log_n_.resize(area + 1);
  for (int n = 0; n <= area; ++n) n_log_n_[n] = n > 0 ? n * std::log(double(n)) : 0.0;
  joint_.assign(o.bins * o.bins, 0);
  hist_l_.assign(o.bins, 0);
  hist_r_.assign(o.bins, 0);
}

bool WindowMutualInformation::valid(int x_l, int x_r, int y) const {
  const int r = o_.radius;
  return y >= r && y < q_left_.rows - r && y < q_right_.rows - r && x_l >= r && x_l < q_left_.cols - r && x_r >= r &&
         x_r < q_right_.cols - r;
}

double WindowMutualInformation::entropy(const std::vector<int>& counts, const std::vector<int>& touched) const {
  // H = log N - (1/N) sum n log n over the occupied bins.
  const int area = (2 * o_.radius + 1) * (2 * o_.radius + 1);
  double s = 0;
  for (int b : touched) s += n_log_n_[counts[b]];
  return std::log(double(area)) - s / area;
}

double WindowMutualInformation::similarity(int x_l, int x_r, int y) const {
  if (!valid(x_l, x_r, y)) return NAN;
  const int r = o_.radius, B = o_.bins;
  touched_joint_.clear();
  touched_l_.clear();
  touched_r_.clear();
  for (int j = -r; j <= r; ++j) {
    const uint8_t* a = q_left_.ptr<uint8_t>(y + j) + x_l;
    const uint8_t* b = q_right_.ptr<uint8_t>(y + j) + x_r;
    for (int i = -r; i <= r; ++i) {
      const int u = a[i], v = b[i], k = u * B + v;
      if (joint_[k]++ == 0) touched_joint_.push_back(k);
      if (hist_l_[u]++ == 0) touched_l_.push_back(u);
      if (hist_r_[v]++ == 0) touched_r_.push_back(v);
    }
  }
  const double hl = entropy(hist_l_, touched_l_), hr = entropy(hist_r_, touched_r_), hj = entropy(joint_, touched_joint_);
  for (int k : touched_joint_) joint_[k] = 0;
  for (int u : touched_l_) hist_l_[u] = 0;
  for (int v : touched_r_) hist_r_[v] = 0;
  if (hl <= 1e-12 || hr <= 1e-12) return NAN;
  return 2.0 * (1.0 - hj / (hl + hr));
}

}  // namespace vti::matching
