#pragma once
// Depth of a host pixel from another image by a search along its epipolar segment (DSO's
// ImmaturePoint::traceOn): 1-px steps over the projected inverse-depth interval, the 8-pixel
// pattern SSD at each step, then a few Gauss-Newton steps on the inverse depth. The same routine
// gives a stereo keyframe its metric depth (the other camera of the pair, same instant) and
// traces immature points in later frames (mono).
#include "core/geometry/camera.hpp"
#include "core/photometric/gradient_image.hpp"
#include "core/photometric/photometric_cost.hpp"

namespace vti::frontend {

struct EpipolarSearchOptions {
  /// Samples along the segment at most. DSO's 99 suits its immature-point trace, whose interval
  /// is narrow; a static stereo search spans the whole inverse-depth range (229 px for the
  /// 320x256 thermal pair, 458 px at 640x512), where 99 samples would step 2-5 px and miss
  /// the minimum on smooth images. The sample spacing is `step_px`, capped by this.
  int max_steps = 1000;
  double step_px = 1.0;             ///< sample spacing along the segment [px] (DSO: 1)
  int gn_iterations = 3;            ///< Gauss-Newton refinement steps (DSO)
  double min_quality = 3.0;         ///< second-best / best energy needed to accept (DSO)
  double max_energy_per_px = 144.0; ///< mean squared residual per pattern pixel to accept (12^2)
  double min_rho = 0.005;           ///< inverse depth range searched for stereo [1/m] (200 m)
  double max_rho = 2.0;             ///< nearest depth searched: 0.5 m
  double huber = 9.0;
  /// Stop a sample's energy sum once it can be neither the best nor the second best (exact: the
  /// same result either way). Not a config key; tests switch it off to check the equality.
  bool prune_scan = true;
  template <class V>
  void visit(V& v) {
    v.field("max_steps", max_steps, "epipolar search samples at most", 5, 5000);
    v.field("step_px", step_px, "sample spacing along the epipolar segment [px]", 0.1, 10.0);
    v.field("gn_iterations", gn_iterations, "Gauss-Newton steps after the search", 0, 20);
    v.field("min_quality", min_quality, "second-best / best energy to accept a match", 1.0, 100.0);
    v.field("max_energy_per_px", max_energy_per_px, "accepted mean squared residual per pixel", 1.0, 1e5);
    v.field("min_rho", min_rho, "smallest inverse depth searched [1/m]", 0.0, 10.0);
    v.field("max_rho", max_rho, "largest inverse depth searched [1/m]", 0.01, 100.0);
    v.field("huber", huber, "Huber threshold in the search energy", 1.0, 1000.0);
  }
};

struct EpipolarResult {
  bool ok = false;
  double rho = 0;                  ///< best inverse depth (host camera)
  double rho_min = 0, rho_max = 0; ///< uncertainty interval (+-1 px along the line)
  double quality = 0;              ///< second-best / best energy
  double energy = 0;               ///< best energy (sum over the pattern)
  double pixel_length = 0;         ///< length of the searched segment [px]
  enum class Fail { kNone, kOutOfBounds, kNoMinimum, kAmbiguous, kHighEnergy } fail = Fail::kNone;
};

/// Searches rho in [rho_lo, rho_hi] for the host patch in `target` seen through T_t_h, with the
/// affine brightness (a, b) mapping host to target intensities.
/// Pinhole projection of a camera-frame point (the undistorted images); false behind the camera.
bool project_pinhole(const CameraModel& K, const Vec3& p_c, Vec2* uv);

EpipolarResult epipolar_search(const photometric::HostPatch& patch, const CameraModel& K_host,
                               const CameraModel& K_target, const photometric::GradientImage& target, const SE3& T_t_h,
                               double rho_lo, double rho_hi, double affine_a, double affine_b,
                               const EpipolarSearchOptions& options);

}  // namespace vti::frontend
