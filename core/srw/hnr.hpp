#pragma once
// Frame weight HNR from an L-level orthonormal 2D Haar DWT:
//   E_low  = mean((cA^L)^4)                       (coarsest approximation)
//   E_high = (1/3) sum_{H,V,D} mean((c^1)^2)     (finest details)
//   HNR    = clip(E_high / (E_low + eps) * 2^B * kappa, 0, 1)
// Per 2x2 block (a b; c d): LL=(a+b+c+d)/2, LH=(a+b-c-d)/2, HL=(a-b+c-d)/2, HH=(a-b-c+d)/2.
// Images whose sides are not multiples of 2^L are cropped to the largest such region.
#include <opencv2/core.hpp>

#include "core/srw/srw_options.hpp"

namespace vti::srw {

struct HaarEnergies {
  double e_low = 0;   ///< mean((cA^L)^4)
  double e_high = 0;  ///< mean over the three level-1 bands of mean(c^2)
};

/// Energies of a CV_32F image (the [0,1] convention of srw_options.hpp).
HaarEnergies haar_energies(const cv::Mat& unit, int levels);

/// E_high / (E_low + eps) * 2^B: the score before kappa and clipping (calibration, tests).
double hnr_score(const HaarEnergies& e, int bit_depth, double eps);

/// clip(score * kappa, 0, 1).
double hnr(const HaarEnergies& e, int bit_depth, const SrwOptions& options);

}  // namespace vti::srw
