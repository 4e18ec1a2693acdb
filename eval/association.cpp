#include "eval/association.hpp"

#include <algorithm>
#include <cmath>

namespace vti::eval {

void matching_time_indices(const std::vector<double>& stamps_1, const std::vector<double>& stamps_2, double max_diff,
                           double offset_2, std::vector<size_t>* ids_1, std::vector<size_t>* ids_2) {
  ids_1->clear();
  ids_2->clear();
  if (stamps_2.empty()) return;
  std::vector<double> s2(stamps_2.size());
  for (size_t i = 0; i < s2.size(); ++i) s2[i] = stamps_2[i] + offset_2;  // evo: stamps_2 += offset_2
  // evo scans all of stamps_2 with argmin(|s2 - s1|). The stamps are sorted, so |s2 - s1| (also
  // in floating point: subtraction is monotonic) falls then rises: the minimum is at one of the
  // two neighbours of the insertion point; equal distances resolve to the lower index, and among
  // equal stamps to the first, as argmin does.
  for (size_t i1 = 0; i1 < stamps_1.size(); ++i1) {
    const double s1 = stamps_1[i1];
    const auto it = std::lower_bound(s2.begin(), s2.end(), s1);
    size_t best;
    if (it == s2.end()) {
      best = s2.size() - 1;
    } else if (it == s2.begin()) {
      best = 0;
    } else {
      const size_t hi = static_cast<size_t>(it - s2.begin());
      const size_t lo = hi - 1;
      best = (std::abs(s2[hi] - s1) < std::abs(s2[lo] - s1)) ? hi : lo;
    }
    // First index among equal values (duplicate stamps would be rejected by the readers, but
    // this keeps argmin semantics for data built in memory).
    while (best > 0 && std::abs(s2[best - 1] - s1) == std::abs(s2[best] - s1)) --best;
    if (std::abs(s2[best] - s1) <= max_diff) {
      ids_1->push_back(i1);
      ids_2->push_back(best);
    }
  }
}

Association associate(const TrajectoryData& gt, const TrajectoryData& est, const AssociationOptions& options) {
  Association a;
  // evo: snd_longer = len(traj_2) > len(traj_1); the shorter one is searched from, and with equal
  // lengths the second (the estimate) is the "short" one.
  const bool est_longer = est.size() > gt.size();
  if (est_longer) {
    a.max_pairs = gt.size();
    matching_time_indices(gt.t_s, est.t_s, options.max_diff_s, options.offset_s, &a.gt_ids, &a.est_ids);
  } else {
    a.max_pairs = est.size();
    matching_time_indices(est.t_s, gt.t_s, options.max_diff_s, -options.offset_s, &a.est_ids, &a.gt_ids);
  }
  return a;
}

}  // namespace vti::eval
