#pragma once
// SRW(x) = HNR(frame) * xi(x), for RGB (B = 8) and TIR (B = 14) frames alike.
#include <opencv2/core.hpp>

#include "core/srw/hnr.hpp"
#include "core/srw/srw_options.hpp"

namespace vti::srw {

/// Raw frame -> CV_32F in [0,1] by the sensor's full scale (2^B - 1). 8-bit colour becomes grey
/// (OpenCV BGR weights); 16-bit counts above full scale are clamped. Float input is taken as
/// already in [0,1].
cv::Mat to_unit(const cv::Mat& raw, int bit_depth);
void to_unit(const cv::Mat& raw, int bit_depth, cv::Mat& out);

struct SrwMap {
  cv::Mat xi;            ///< CV_32F point weight (units of the [0,1] image per pixel)
  cv::Mat gradient;      ///< Sobel magnitude G
  cv::Mat flat;          ///< CV_8U, 255 where the local entropy H <= tau_H (flat_mask.hpp). H itself
                         ///< is not computed per frame: call local_entropy() to draw or inspect it.
  HaarEnergies energies;
  double hnr_score = 0;  ///< unclipped E_high/(E_low+eps)*2^B
  double hnr = 0;        ///< frame weight in [0,1]
  cv::Mat srw;           ///< hnr * xi, CV_32F, finite and >= 0
  cv::Mat scratch;       ///< quantised image (or H on the general path), kept so a reused SrwMap allocates nothing
};

/// Computes every part from a [0,1] image (see to_unit).
SrwMap compute_srw_unit(const cv::Mat& unit, int bit_depth, const SrwOptions& options);
/// Same, into `out`, reusing its buffers when the size is unchanged (per-frame use).
void compute_srw_unit(const cv::Mat& unit, int bit_depth, const SrwOptions& options, SrwMap& out);

/// Convenience: to_unit then compute_srw_unit.
SrwMap compute_srw(const cv::Mat& raw, int bit_depth, const SrwOptions& options);

}  // namespace vti::srw
