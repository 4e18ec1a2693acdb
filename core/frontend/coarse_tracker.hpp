#pragma once
// Coarse-to-fine direct image alignment of a new frame against a reference keyframe's sparse
// inverse-depth map (DSO's CoarseTracker): single-pixel residuals I_new[pi(T p)] - (e^alpha I_ref + b),
// Huber weights, Levenberg-Marquardt over (T_new_ref, alpha, b) from the coarsest level down.
#include <array>
#include <vector>

#include "core/geometry/camera.hpp"
#include "core/photometric/image_pyramid.hpp"

namespace vti::frontend {

struct CoarseTrackerOptions {
  double huber = 20.0;                 ///< Huber cutoff (DSO's coarse tracker), 0..255 scale
  double saturated_fraction = 0.6;     ///< above this share of Huber-saturated residuals the cutoff doubles
  int max_iterations = 8;              ///< LM iterations per level
  double lambda_initial = 0.01;        ///< LM damping (DSO)
  double min_update = 1e-4;            ///< stop a level once |increment| is below this
  int max_levels = 5;                  ///< pyramid levels used
  double max_rmse = 25.0;              ///< a result above this final RMSE is a failure
  double min_inlier_fraction = 0.3;    ///< fraction of points with a residual at level 0
  bool estimate_affine = true;         ///< optimise (alpha, b); off: fixed at their initial values
  template <class V>
  void visit(V& v) {
    v.field("huber", huber, "Huber cutoff of the coarse tracker", 1.0, 1000.0);
    v.field("saturated_fraction", saturated_fraction, "double the cutoff above this saturated share", 0.0, 1.0);
    v.field("max_iterations", max_iterations, "LM iterations per pyramid level", 1, 100);
    v.field("lambda_initial", lambda_initial, "initial LM damping", 0.0, 1e6);
    v.field("min_update", min_update, "stop a level when the increment norm is below this", 0.0, 1.0);
    v.field("max_levels", max_levels, "pyramid levels used for tracking", 1, 8);
    v.field("max_rmse", max_rmse, "final RMSE above which tracking failed", 1.0, 1000.0);
    v.field("min_inlier_fraction", min_inlier_fraction, "min fraction of points with residuals", 0.0, 1.0);
    v.field("estimate_affine", estimate_affine, "estimate the relative affine brightness");
  }
};

/// A reference point: level-0 pinhole pixel in the reference camera and its inverse depth.
struct DepthPoint {
  double u = 0, v = 0, rho = 0;
};

/// The reference keyframe prepared for tracking: per level, points (pixel sums merged into
/// coarse cells) with their reference intensity.
class TrackingReference {
 public:
  TrackingReference() = default;
  TrackingReference(const photometric::ImagePyramid& ref, const CameraModel& K0, const std::vector<DepthPoint>& points,
                    int max_levels);
  struct LevelPoint {
    double u, v, rho, intensity;
  };
  int levels() const { return static_cast<int>(levels_.size()); }
  const std::vector<LevelPoint>& points(int l) const { return levels_[l]; }
  const CameraModel& K(int l) const { return K_[l]; }
  size_t num_points() const { return levels_.empty() ? 0 : levels_[0].size(); }

 private:
  std::vector<std::vector<LevelPoint>> levels_;
  std::vector<CameraModel> K_;
};

struct TrackingResult {
  bool success = false;
  SE3 T_new_ref;
  double alpha = 0, b = 0;       ///< relative affine: I_new ~ e^alpha I_ref + b
  double alpha1 = 0, b1 = 0;     ///< the partner stream's, when it was aligned too
  int streams = 1;               ///< streams aligned: 1 (host) or 2 (host and partner)
  double rmse = 1e9;             ///< final level-0 RMSE (Huber-weighted energy / count, sqrt)
  double coarsest_rmse = 1e9;    ///< RMSE after the coarsest level (used to reject hypotheses early)
  double inlier_fraction = 0;
  int iterations = 0;
  /// Mean squared pixel flow (level 0) from the translation only, and from the full warp (DSO's
  /// keyframe criterion); and the rotation-only flow.
  double flow_t = 0, flow_full = 0, flow_rt = 0;
};

/// A second camera of the rig aligned in the same solve (the cross-spectral TIR camera): its own
/// reference depth map and frame pyramid, the same body motion, its own affine brightness.
struct PartnerStream {
  const TrackingReference* ref = nullptr;
  const photometric::ImagePyramid* frame = nullptr;
  SE3 T_cs_c0;  ///< the partner camera seen from the host camera
};

class CoarseTracker {
 public:
  explicit CoarseTracker(CoarseTrackerOptions options = {}) : o_(options) {}
  /// Aligns `frame` to `ref` from the initial guess. `abort_rmse` > 0 stops after the coarsest
  /// level if its RMSE exceeds it (DSO's test on alternative hypotheses).
  TrackingResult track(const TrackingReference& ref, const photometric::ImagePyramid& frame, const SE3& T_new_ref_init,
                       double alpha_init, double b_init, double abort_rmse = -1) const;
  /// Both streams at once: T is the host camera's motion, (alpha, b) per stream in `ab_init`
  /// (host, partner). Energies add up; RMSE and inlier fraction are over both streams' points.
  TrackingResult track(const TrackingReference& ref, const photometric::ImagePyramid& frame,
                       const PartnerStream& partner, const SE3& T_init, const std::array<double, 4>& ab_init,
                       double abort_rmse = -1) const;
  const CoarseTrackerOptions& options() const { return o_; }

 private:
  CoarseTrackerOptions o_;
};

}  // namespace vti::frontend
