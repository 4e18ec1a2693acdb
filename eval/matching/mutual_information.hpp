#pragma once
// Windowed mutual information between two 8-bit images, the one candidate cost of the issue's
// list (FACTS.md F) the matcher's descriptors do not cover: invariant to any one-to-one intensity
// mapping (a polarity flip included) because it looks only at the joint histogram. Each image is
// histogram-equalised and quantised to `bins` levels once; a window pair's similarity is the
// entropy correlation coefficient ECC = 2 (1 - H(L,R) / (H(L) + H(R))) in [0, 1] (0: independent,
// 1: one determines the other), so 1 - ECC is a cost like the descriptors' 1 - cosine.
#include <opencv2/core.hpp>
#include <vector>

namespace vti::matching {

struct MutualInformationOptions {
  int radius = 10;  ///< window (2r+1)^2 [px]
  int bins = 16;    ///< intensity levels after equalisation
};

class WindowMutualInformation {
 public:
  WindowMutualInformation(const cv::Mat& left, const cv::Mat& right, const MutualInformationOptions& options = {});
  /// Both windows lie wholly inside their images.
  bool valid(int x_l, int x_r, int y) const;
  /// ECC of the left window at (x_l, y) and the right one at (x_r, y); NaN if not valid() or a
  /// window is flat (zero entropy).
  double similarity(int x_l, int x_r, int y) const;

 private:
  double entropy(const std::vector<int>& counts, const std::vector<int>& touched) const;
  cv::Mat q_left_, q_right_;  // CV_8U levels 0..bins-1
  MutualInformationOptions o_;
  std::vector<double> n_log_n_;  // n log n for n = 0..window area
  // Scratch histograms (the object is used from one thread).
  mutable std::vector<int> joint_, hist_l_, hist_r_;
  mutable std::vector<int> touched_joint_, touched_l_, touched_r_;
};

}  // namespace vti::matching
