#pragma once
// DSO's keyframe criterion (FullSystem::deliverTrackedFrame): optical flow from translation and
// from the full warp, normalised by the image size, plus the brightness change; also when the
// tracking RMSE doubled against the first frame tracked on this keyframe, or too much time passed
// (long IMU preintegration intervals lose accuracy).
#include <cmath>

#include "core/frontend/coarse_tracker.hpp"

namespace vti::frontend {

struct KeyframePolicyOptions {
  double weight_translation = 0.04;  ///< setting_maxShiftWeightT / (640+480)
  double weight_full = 0.02;         ///< setting_maxShiftWeightRT / (640+480)
  double weight_affine = 2.0;        ///< setting_maxAffineWeight
  double threshold = 1.0;            ///< new keyframe when the weighted sum exceeds this
  double rmse_factor = 2.0;          ///< or when the RMSE exceeds this multiple of the first one
  double max_interval_s = 0.5;       ///< or after this long
  double min_interval_s = 0.0;       ///< never sooner than this
  template <class V>
  void visit(V& v) {
    v.field("weight_translation", weight_translation, "weight of the translational flow", 0.0, 10.0);
    v.field("weight_full", weight_full, "weight of the full-warp flow", 0.0, 10.0);
    v.field("weight_affine", weight_affine, "weight of |log a_rel|", 0.0, 100.0);
    v.field("threshold", threshold, "keyframe when the weighted sum exceeds this", 0.01, 100.0);
    v.field("rmse_factor", rmse_factor, "keyframe when RMSE grows by this factor", 1.0, 100.0);
    v.field("max_interval_s", max_interval_s, "longest time between keyframes [s]", 0.01, 100.0);
    v.field("min_interval_s", min_interval_s, "shortest time between keyframes [s]", 0.0, 100.0);
  }
};

/// The weighted flow score; `w`, `h` the level-0 image size. The weights are DSO's, given per
/// 640x480 image, hence the (640+480)/(w+h) normalisation.
inline double keyframe_score(const TrackingResult& r, int w, int h, const KeyframePolicyOptions& o) {
  const double norm = (640.0 + 480.0) / (w + h);
  return o.weight_translation * norm * std::sqrt(r.flow_t) + o.weight_full * norm * std::sqrt(r.flow_full) +
         o.weight_affine * std::fabs(r.alpha);
}

inline bool needs_keyframe(const TrackingResult& r, int w, int h, double first_rmse, double dt_s,
                           const KeyframePolicyOptions& o) {
  if (dt_s < o.min_interval_s) return false;
  if (dt_s >= o.max_interval_s) return true;
  if (keyframe_score(r, w, h, o) > o.threshold) return true;
  return first_rmse > 0 && r.rmse > o.rmse_factor * first_rmse;
}

}  // namespace vti::frontend
