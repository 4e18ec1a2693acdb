#pragma once
// The estimation: per-camera intrinsics (OpenCV's planar calibration as the start, then a Ceres
// refinement in the chosen distortion model), the camera poses relative to the reference camera
// (averaged over shared views), and the joint Ceres adjustment of every intrinsic, every relative
// pose and every board pose over all views, with a Huber loss.
#include "core/io/calib_target.hpp"
#include "eval/calib/calib_options.hpp"
#include "eval/calib/types.hpp"

namespace vti::calib {

/// Intrinsics and per-view board poses of one camera from its own views.
void calibrate_camera(CameraData& cam, const io::CircleGridTarget& target, const CalibOptions& options);

/// Relative poses (cams[0] is the reference) and board poses from the per-camera estimates.
BoardPoses init_rig(std::vector<CameraData>& cams);

/// Joint adjustment; updates the estimates, the board poses and every view's RMS. Returns the
/// final cost's summary line.
std::string solve_joint(std::vector<CameraData>& cams, BoardPoses& boards, const io::CircleGridTarget& target,
                        const CalibOptions& options);

/// Marks views whose RMS exceeds max(outlier_min_px, outlier_factor * camera median) as dropped,
/// with the reason. Returns the number dropped.
int drop_outlier_views(std::vector<CameraData>& cams, const CalibOptions& options);

/// obs = measured - perspective bias under the current estimate (bias.hpp).
void correct_bias(std::vector<CameraData>& cams, const BoardPoses& boards, const io::CircleGridTarget& target);

/// Reprojection residuals of one view under the current estimate (pixels, per point).
std::vector<Vec2> view_residuals(const CameraData& cam, const View& view, const SE3& T_ref_board,
                                 const io::CircleGridTarget& target);

}  // namespace vti::calib
