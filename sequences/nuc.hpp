#pragma once
// When the thermal cameras run their non-uniformity correction: two forced NUCs after power-up,
// then periodic ones, plus (optionally) one placed where the yaw rate peaks, so that a stream
// pause coincides with a fast turn. Each pause lasts 0.5-1.5 s; the first frames after it may
// repeat the frozen image.
#include <vector>

#include "sequences/spec.hpp"
#include "sequences/trajectory.hpp"

namespace vti::sequences {

struct NucEvent {
  double start_s = 0, end_s = 0;  ///< frames with start <= t < end are missing
  int frozen_frames = 0;          ///< frames after the pause that repeat the last image before it
  bool in_fast_turn = false;
};

std::vector<NucEvent> schedule_nucs(const Profile& profile, const PlatformTrajectory& traj, uint64_t seed);

/// Index of the NUC epoch at time t (number of NUCs that ended at or before t), and the time of
/// that last NUC's end (0 before the first).
int nuc_epoch(const std::vector<NucEvent>& nucs, double t, double* last_end_s);

}  // namespace vti::sequences
