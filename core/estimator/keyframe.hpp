#pragma once
// Window state: keyframes with their parameter blocks (owned here, pointed to by Ceres) and the
// points they host.
#include <array>
#include <memory>
#include <vector>

#include "core/backend/parameter_blocks.hpp"
#include "core/estimator/frame.hpp"
#include "core/estimator/srw_weighting.hpp"
#include "core/imu/preintegration.hpp"
#include "core/photometric/photometric_cost.hpp"

namespace vti::estimator {

/// An active point: hosted in camera `cam` of its keyframe (index into Rig::cams; observed in the
/// same camera of the other keyframes), inverse depth rho (1/z, host camera).
struct MapPoint {
  photometric::HostPatch patch;
  int cam = 0;                  ///< index into rig.cams of the camera hosting the point
  double rho = 0;               ///< a Ceres parameter block (1 double)
  bool from_stereo = false;     ///< depth initialised from the static stereo pair
  int good_residuals = 0;       ///< residuals kept after the last solve
  bool dropped = false;
  /// A prior (rho_prior, prior_sigma) on rho; prior_sigma 0 = none. Mono before the IMU
  /// initialisation: it holds the scale of the visual map. Cross-spectral: a metric prior from an
  /// RGB-TIR match (`metric_prior`), under a robust loss.
  double rho_prior = 0, prior_sigma = 0;
  bool metric_prior = false;
  std::vector<int> outlier_targets;  ///< keyframe ids (-1 = stereo) whose residual was rejected
  bool is_outlier_for(int target_id) const {
    for (int t : outlier_targets)
      if (t == target_id) return true;
    return false;
  }
};

struct Keyframe {
  int id = 0;
  Timestamp t_ns = 0;
  PreparedFramePtr frame;
  backend::PoseBlock pose;                       ///< T_w_b
  backend::SpeedBiasBlock speed_bias;            ///< v_w, b_g, b_a
  std::array<std::array<double, 2>, 2> affine{};  ///< per camera (a, b)
  std::vector<MapPoint> points;
  std::array<PatchWeighting, 2> weighting;  ///< per camera: SRW of the points it hosts
  /// Preintegration from the previous keyframe in the window (null for the first).
  std::shared_ptr<imu::Preintegration> preint;
  bool pose_fixed = false;  ///< no IMU: the first keyframe fixes the gauge

  SE3 T_w_b() const { return backend::block_to_se3(pose.data()); }
  Vec3 velocity() const { return speed_bias.head<3>(); }
  Vec3 gyro_bias() const { return speed_bias.segment<3>(3); }
  Vec3 accel_bias() const { return speed_bias.tail<3>(); }
};

}  // namespace vti::estimator
