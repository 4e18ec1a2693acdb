#include "core/srw/srw.hpp"

#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/srw/ewg.hpp"
#include "core/srw/flat_mask.hpp"

namespace vti::srw {

cv::Mat to_unit(const cv::Mat& raw, int bit_depth) {
  cv::Mat out;
  to_unit(raw, bit_depth, out);
  return out;
}

void to_unit(const cv::Mat& raw, int bit_depth, cv::Mat& out) {
  require(!raw.empty(), "to_unit: empty image");
  require(bit_depth >= 1 && bit_depth <= 16, "bit depth must be in [1, 16]", {"", 0, "bit_depth"});
  cv::Mat grey = raw;
  if (raw.channels() == 3) cv::cvtColor(raw, grey, cv::COLOR_BGR2GRAY);
  else if (raw.channels() == 4) cv::cvtColor(raw, grey, cv::COLOR_BGRA2GRAY);
  require(grey.channels() == 1, "to_unit: expected 1, 3 or 4 channels");
  if (grey.depth() == CV_32F) {
    grey.copyTo(out);
    return;
  }
  const double full = std::ldexp(1.0, bit_depth) - 1.0;
  grey.convertTo(out, CV_32F, 1.0 / full);
  if (grey.depth() != CV_8U || bit_depth < 8) cv::min(out, 1.0, out);  // counts beyond 2^B - 1
}

SrwMap compute_srw_unit(const cv::Mat& unit, int bit_depth, const SrwOptions& options) {
  SrwMap m;
  compute_srw_unit(unit, bit_depth, options, m);
  return m;
}

void compute_srw_unit(const cv::Mat& unit, int bit_depth, const SrwOptions& m_opt, SrwMap& m) {
  sobel_magnitude(unit, m.gradient);
  flat_mask(unit, m_opt.entropy_patch, m_opt.entropy_levels, m_opt.entropy_two_phase, m_opt.tau_h, m.flat, m.scratch);
  combine_xi_flat(m.gradient, m.flat, m_opt, m.xi);
  m.energies = haar_energies(unit, m_opt.haar_levels);
  m.hnr_score = hnr_score(m.energies, bit_depth, m_opt.eps);
  m.hnr = hnr(m.energies, bit_depth, m_opt);
  cv::multiply(m.xi, cv::Scalar(m.hnr), m.srw);
}

SrwMap compute_srw(const cv::Mat& raw, int bit_depth, const SrwOptions& options) {
  return compute_srw_unit(to_unit(raw, bit_depth), bit_depth, options);
}

}  // namespace vti::srw
