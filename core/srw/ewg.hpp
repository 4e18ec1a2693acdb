#pragma once
// Point weight xi: the entropy-weighted gradient (Kim et al., T-RO 2020, as used by the SRW paper).
//   xi = max( 1[G >= r*E[G]] * G  -  1[H <= tau_H] * E[G], 0 )
// G is the Sobel magnitude on the [0,1] image, H the local Shannon entropy in bits.
#include <opencv2/core.hpp>

#include "core/srw/srw_options.hpp"

namespace vti::srw {

/// Unnormalised 3x3 Sobel magnitude of a CV_32F image (replicated border), CV_32F.
/// The `out` overloads reuse the caller's buffers (cv::Mat::create): at 25 Hz, fresh 1.3 MB
/// maps cost more in page faults than the arithmetic.
cv::Mat sobel_magnitude(const cv::Mat& unit);
void sobel_magnitude(const cv::Mat& unit, cv::Mat& out);

/// Local Shannon entropy (bits) over a patch x patch window (replicated border) of the [0,1]
/// image quantised to `levels` bins: q = floor(v * (levels-1) + 1/2 - phase). CV_32F.
/// two_phase: the minimum over phase 0 and phase 1/2. A flat region whose noise spans less than
/// half a bin is then single-valued in at least one grid even when it sits on a bin edge, where
/// one grid alone would report up to 1 bit (see srw_options.hpp). On integer 8-bit data both
/// phases give the same partition, so RGB keeps the plain 8-bit entropy of Kim et al.
cv::Mat local_entropy(const cv::Mat& unit, int patch, int levels, bool two_phase = true);
/// `scratch` holds the quantised image between calls.
void local_entropy(const cv::Mat& unit, int patch, int levels, bool two_phase, cv::Mat& out, cv::Mat& scratch);

/// xi from precomputed G and H (thresholds H at options.tau_h, then combine_xi_flat).
cv::Mat combine_xi(const cv::Mat& grad, const cv::Mat& entropy, const SrwOptions& options);
void combine_xi(const cv::Mat& grad, const cv::Mat& entropy, const SrwOptions& options, cv::Mat& xi);
/// xi from G and the CV_8U indicator flat = 1[H <= tau_H] (non-zero = flat; see flat_mask.hpp).
void combine_xi_flat(const cv::Mat& grad, const cv::Mat& flat, const SrwOptions& options, cv::Mat& xi);

/// xi of a CV_32F [0,1] image (through flat_mask: no entropy map for the default options).
cv::Mat point_weight_xi(const cv::Mat& unit, const SrwOptions& options);

}  // namespace vti::srw
