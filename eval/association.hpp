#pragma once
// Timestamp association, as evo's sync.associate_trajectories: every pose of the trajectory with
// fewer poses is matched to the nearest stamp of the other (first index on ties, np.argmin), and
// kept when |dt| <= max_diff. Not one-to-one, no interpolation. The offset is added to the
// estimate's stamps (evo's offset_2 on the second trajectory).
#include <cstddef>
#include <vector>

#include "eval/trajectory_data.hpp"

namespace vti::eval {

struct AssociationOptions {
  double max_diff_s = 0.01;  ///< evo's --t_max_diff default
  double offset_s = 0.0;     ///< added to the estimate's stamps (evo's --t_offset)
};

struct Association {
  std::vector<size_t> gt_ids;   ///< into the ground truth, one per match
  std::vector<size_t> est_ids;  ///< into the estimate, same length
  size_t max_pairs = 0;         ///< poses of the shorter trajectory (evo's "of max. N possible")
  size_t size() const { return gt_ids.size(); }
};

/// evo's matching_time_indices: for each stamp of `stamps_1`, the nearest of `stamps_2 + offset_2`.
void matching_time_indices(const std::vector<double>& stamps_1, const std::vector<double>& stamps_2, double max_diff,
                           double offset_2, std::vector<size_t>* ids_1, std::vector<size_t>* ids_2);

/// Associates ground truth (evo's first trajectory) with the estimate (its second).
Association associate(const TrajectoryData& gt, const TrajectoryData& est, const AssociationOptions& options = {});

}  // namespace vti::eval
