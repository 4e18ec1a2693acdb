#pragma once
// Trajectory alignment on matched positions: Umeyama (1991) as evo's geometry.umeyama_alignment,
// SE(3) (default, no scale) or Sim(3); a 4-DoF position+yaw variant for VIO (gravity is
// observable, so only yaw and translation are free); or none. The result maps the estimate's world
// frame into the ground truth's: p_gt ~ s * R * p_est + t.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/trajectory_data.hpp"

namespace vti::eval {

enum class AlignMode { kSE3, kSim3, kPosYaw, kNone };

/// "se3" | "sim3" | "posyaw" | "none"; throws vti::Error naming `field` otherwise.
AlignMode parse_align_mode(const std::string& name, const std::string& field = "align");
std::string align_mode_name(AlignMode mode);

struct Alignment {
  AlignMode mode = AlignMode::kNone;
  Mat3 R = Mat3::Identity();  ///< R_gt_est
  Vec3 t = Vec3::Zero();      ///< t_gt_est
  double scale = 1.0;
  nlohmann::json to_json() const;
};

/// evo's umeyama_alignment(x = estimate, y = ground truth). Throws on a degenerate covariance
/// (fewer than 2 singular values above machine epsilon) and on size mismatch.
Alignment umeyama(const std::vector<Vec3>& x_est, const std::vector<Vec3>& y_gt, bool with_scale);

/// Closed-form yaw (rotation about world z) + translation minimising the same squared error.
Alignment align_position_yaw(const std::vector<Vec3>& x_est, const std::vector<Vec3>& y_gt);

/// Dispatch on mode; kNone gives the identity.
Alignment compute_alignment(AlignMode mode, const std::vector<Vec3>& x_est, const std::vector<Vec3>& y_gt);

/// Applies the alignment to every pose as evo does: positions scaled first (Sim(3)), then
/// left-multiplied by [R | t], rotations included.
void apply_alignment(const Alignment& a, TrajectoryData* traj);

}  // namespace vti::eval
