#pragma once
// APE and RPE on associated (index-aligned) trajectories, as evo's metrics.APE / metrics.RPE:
// - APE translation: ||p_est - p_gt||; APE rotation: angle of R_est^T R_gt in degrees.
// - RPE: E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), Q ground truth, P estimate; translation ||t(E)||,
//   rotation angle(R(E)) in degrees.
// - Pairs as evo's filters.filter_pairs_by_index / filter_pairs_by_path, chosen on the estimate
//   by default (evo's pairs_from_reference = false).
// Rotation angles are taken as scipy's Rotation.from_matrix(R).magnitude() (evo's so3_log_angle):
// via the unit quaternion, 2 atan2(|v|, |w|), which stays exact for the tiny angles of RPE.
#include <string>
#include <utility>
#include <vector>

#include "eval/trajectory_data.hpp"

namespace vti::eval {

enum class DeltaUnit { kFrames, kMeters };
/// "f"/"frames" | "m"/"meters"/"metres"; throws vti::Error otherwise.
DeltaUnit parse_delta_unit(const std::string& name, const std::string& field = "delta_unit");
/// "f" or "m" (evo prints "frames"/"m").
std::string delta_unit_name(DeltaUnit unit);

using IdPairs = std::vector<std::pair<size_t, size_t>>;

/// Geodesic angle of a rotation matrix in radians, [0, pi].
double rotation_angle_rad(const Mat3& R);

/// Pairs by index distance: all_pairs -> (i, i + delta) for every i; otherwise consecutive
/// pairs of 0, delta, 2 delta, ...
IdPairs pairs_by_frames(size_t n_poses, size_t delta, bool all_pairs);

/// Pairs by travelled path length on `positions`.
/// Consecutive: walk the poses summing step lengths; when the sum reaches delta record the index
/// and reset; pairs join consecutive recorded indices (so the first pair starts where the path
/// first reached delta, as in evo). All pairs: for each i the j > i whose path length from i is
/// nearest to delta (first on ties), kept when within `tol`.
IdPairs pairs_by_path(const std::vector<Vec3>& positions, double delta, double tol, bool all_pairs);

/// APE per pose. Inputs are index-aligned (same size).
std::vector<double> ape_translation(const TrajectoryData& gt, const TrajectoryData& est);
std::vector<double> ape_rotation_deg(const TrajectoryData& gt, const TrajectoryData& est);

struct RelativeErrors {
  std::vector<double> trans_m;
  std::vector<double> rot_deg;
};
/// RPE per pair.
RelativeErrors rpe(const TrajectoryData& gt, const TrajectoryData& est, const IdPairs& pairs);

}  // namespace vti::eval
