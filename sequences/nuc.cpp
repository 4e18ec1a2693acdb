#include "sequences/nuc.hpp"

#include <algorithm>
#include <cmath>

#include "sequences/noise.hpp"

namespace vti::sequences {

std::vector<NucEvent> schedule_nucs(const Profile& profile, const PlatformTrajectory& traj, uint64_t seed) {
  SeqRng rng(hash_combine(seed, 0x40C));
  const double T = traj.duration_s();
  std::vector<double> starts(profile.nuc_startup_s.begin(), profile.nuc_startup_s.end());
  if (!starts.empty())
    for (double t = starts.back() + profile.nuc_period_s; t < T - 1.0; t += profile.nuc_period_s) starts.push_back(t);
  double turn_t = -1;
  if (profile.nuc_in_fast_turn) {
    double best = 0;
    for (double t = 0; t < T - 2.0; t += 0.02) {
      const double w = std::abs(traj.state(t).omega_b.z());
      if (w > best) best = w, turn_t = t;
    }
    if (turn_t >= 0) {
      const double s = std::max(0.0, turn_t - 0.4);
      // The turn NUC replaces any periodic one closer than 3 s.
      starts.erase(std::remove_if(starts.begin() + std::min<size_t>(2, starts.size()), starts.end(),
                                  [&](double x) { return std::abs(x - s) < 3.0; }),
                   starts.end());
      starts.push_back(s);
    }
  }
  std::sort(starts.begin(), starts.end());
  std::vector<NucEvent> out;
  for (double s : starts) {
    if (s >= T - 0.2) continue;
    const bool in_turn = turn_t >= 0 && std::abs(s - std::max(0.0, turn_t - 0.4)) < 1e-9;
    // The camera streams again for a moment before the next NUC: a NUC due earlier waits.
    if (!out.empty() && s < out.back().end_s + 0.3) s = out.back().end_s + 0.3;
    if (s >= T - 0.2) continue;
    NucEvent e;
    e.start_s = s;
    e.end_s = s + rng.uniform(0.5, 1.5);
    e.frozen_frames = rng.integer(0, 3);
    e.in_fast_turn = in_turn;
    out.push_back(e);
  }
  return out;
}

int nuc_epoch(const std::vector<NucEvent>& nucs, double t, double* last_end_s) {
  int epoch = 0;
  *last_end_s = 0;
  for (const auto& e : nucs)
    if (e.end_s <= t) ++epoch, *last_end_s = e.end_s;
  return epoch;
}

}  // namespace vti::sequences
