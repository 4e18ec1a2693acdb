#pragma once
// The "no information" indicator of xi, flat(x) = 1[H_bits(x) <= tau_H], without the entropy.
//
// xi reads the local entropy only through this threshold. For a 3x3 window the entropies below
// one bit are 0 (all 9 bins equal), 0.503 (8/1), 0.764 (7/2) and 0.918 (6/3); every other
// partition of 9 samples is above 0.98 bits. So for tau_H below 0.764 the indicator is a
// statement about the multiplicity of the most common bin alone: >= 9 for tau_H < 0.503, >= 8
// for 0.503 <= tau_H < 0.764 (the default 0.6). That needs byte compares, no histogram and no
// logs. Other patches, more than 256 levels, or tau_H >= 0.764 fall back to thresholding
// local_entropy, which is exact for any setting but several times slower.
#include <opencv2/core.hpp>

namespace vti::srw {

/// The multiplicity of the most common bin that decides "H <= tau_h" for this window and
/// quantisation (9 or 8), or 0 when the fast path does not apply and the entropy is needed.
/// Values of tau_h within 1e-6 bits of 0.503 are left to the entropy path, where float
/// rounding of the entropy itself decides.
int flat_min_multiplicity(int patch, int levels, double tau_h);

/// CV_8U map, 255 where the local entropy (as local_entropy(unit, patch, levels, two_phase)
/// defines it, minimum over both grids when two_phase) is <= tau_h, else 0. Uses the
/// multiplicity test when flat_min_multiplicity() says so, else the entropy. `scratch` keeps
/// the quantised image between calls (a reused one allocates nothing on the fast path).
void flat_mask(const cv::Mat& unit, int patch, int levels, bool two_phase, double tau_h, cv::Mat& out,
               cv::Mat& scratch);
cv::Mat flat_mask(const cv::Mat& unit, int patch, int levels, bool two_phase, double tau_h);

}  // namespace vti::srw
