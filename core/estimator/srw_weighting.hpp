#pragma once
// The Spectral Reliability Weight of a keyframe camera's image, applied to the photometric
// residuals of the points it hosts: w_k = HNR(frame) * clip(xi(p_k) / m, 0, max_point_weight) for
// pattern pixel p_k, where m is the median xi at the centres of the points the keyframe camera
// gets when it is inserted. Dividing by m makes the weights of the two modalities comparable: xi
// is a gradient on the sensor's full scale, and a 14-bit thermal scene uses a small band of it,
// so raw xi of TIR is far below RGB's. The frame weight HNR then says how much the frame is worth.
// The weight multiplies the pattern pixel's sqrt gradient weight by sqrt(w_k): sqrt(w) * r inside
// the Huber loss (core/srw/README.md).
#include <vector>

#include <opencv2/core.hpp>

#include "core/estimator/camera_stream.hpp"
#include "core/estimator/options.hpp"
#include "core/photometric/photometric_cost.hpp"

namespace vti::estimator {

/// One keyframe camera's weight inputs, on the undistorted pinhole grid of its pyramid.
struct PatchWeighting {
  bool enabled = false;  ///< false: every weight is 1 (SRW off, or no image)
  cv::Mat xi;            ///< CV_32F point weight, undistorted
  double hnr = 1.0;      ///< frame weight (1 for RGB unless srw.rgb_hnr)
  double xi_median = 0;  ///< normaliser m; 0 until normalise() saw points
  /// Sets m from the pattern centres of `patches` (the keyframe camera's first points).
  void normalise(const std::vector<const photometric::HostPatch*>& patches);
  /// Pattern pixel k's weight for a patch at uv.
  double weight(const Vec2& uv, int k, double max_point_weight) const;
  /// Multiplies the patch's sqrt weights by sqrt(w_k).
  void apply(photometric::HostPatch* patch, double max_point_weight) const;
};

/// The weighting of a raw image of `cam` (SRW off: a disabled weighting).
PatchWeighting make_patch_weighting(const CameraStream& cam, const cv::Mat& raw, const SrwWeightOptions& o);

}  // namespace vti::estimator
