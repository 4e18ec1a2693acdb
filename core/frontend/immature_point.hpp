#pragma once
// Immature points (DSO's ImmaturePoint): a selected pixel of a keyframe whose inverse depth is
// only known as an interval. Every later frame with a tracked pose searches the interval's
// epipolar segment (epipolar_search, 1-px steps, at most 99, then Gauss-Newton) and narrows
// it to the best match +- its expected pixel error. A point whose last search was good, whose
// pixel interval is under 8 px and whose quality (second-best / best energy) exceeds 3 is ready
// to become an active window point; one that leaves the image or is an outlier twice is dropped.
#include <limits>

#include "core/frontend/epipolar_search.hpp"

namespace vti::frontend {

struct ImmaturePointOptions {
  int max_steps = 99;                  ///< epipolar samples per trace (DSO)
  double max_pixel_interval = 8.0;     ///< activation: uncertainty along the line below this [px] (DSO)
  double min_quality = 3.0;            ///< activation: second-best / best energy above this (DSO)
  /// A trace is skipped when the interval already spans fewer pixels than this many times the
  /// expected error (DSO's setting_trace_minImprovementFactor): it would not narrow it.
  double min_improvement_factor = 2.0;
  double slack_interval_px = 1.5;      ///< intervals shorter than this are not searched again (DSO)
  int max_outlier_traces = 2;          ///< dropped after this many high-energy traces
  template <class V>
  void visit(V& v) {
    v.field("max_steps", max_steps, "epipolar samples per immature-point trace", 5, 1000);
    v.field("max_pixel_interval", max_pixel_interval, "activate when the pixel interval is below this [px]", 0.5, 100.0);
    v.field("min_quality", min_quality, "activate when second-best / best energy exceeds this", 1.0, 100.0);
    v.field("min_improvement_factor", min_improvement_factor, "skip a trace that cannot narrow the interval by this factor", 0.0, 100.0);
    v.field("slack_interval_px", slack_interval_px, "intervals shorter than this [px] are not searched again", 0.0, 100.0);
    v.field("max_outlier_traces", max_outlier_traces, "drop a point after this many outlier traces", 1, 100);
  }
};

enum class TraceStatus {
  kNone,         ///< never traced
  kGood,         ///< interval narrowed to the match
  kSkipped,      ///< interval already shorter than the slack: nothing to search
  kBadCondition, ///< the epipolar line runs along an edge: no improvement possible
  kAmbiguous,    ///< a second minimum as good (or a minimum at the near end): interval kept
  kOutlier,      ///< no match of acceptable energy
  kOutOfBounds,  ///< the segment left the image or went behind the camera: drop
};

struct ImmaturePoint {
  photometric::HostPatch patch;
  Eigen::Matrix2d grad_h = Eigen::Matrix2d::Zero();  ///< sum of g g^T over the host pattern
  double rho_min = 0, rho_max = 0;  ///< inverse depth interval (host camera) [1/m]
  double quality = 0;               ///< of the last search that gave one
  double pixel_interval = std::numeric_limits<double>::infinity();  ///< uncertainty along the last line [px]
  TraceStatus last = TraceStatus::kNone;
  int good_traces = 0, outlier_traces = 0;
  bool dropped = false;
  double rho() const { return 0.5 * (rho_min + rho_max); }
};

/// A new immature point at host pixel uv with the interval [rho_min, rho_max].
ImmaturePoint make_immature_point(const photometric::GradientImage& host, const Vec2& uv, double gradient_c,
                                  double rho_min, double rho_max);

/// Traces `p` in `target` seen through T_t_h (target camera from host camera) with the affine
/// brightness I_t ~ a I_h + b. Updates the interval, quality and status; sets `dropped`.
TraceStatus trace_immature_point(ImmaturePoint* p, const CameraModel& K_host, const CameraModel& K_target,
                                 const photometric::GradientImage& target, const SE3& T_t_h, double affine_a,
                                 double affine_b, const EpipolarSearchOptions& search, const ImmaturePointOptions& o);

/// DSO's activation test.
bool ready_to_activate(const ImmaturePoint& p, const ImmaturePointOptions& o);

}  // namespace vti::frontend
