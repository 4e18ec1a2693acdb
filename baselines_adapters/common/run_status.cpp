#include "baselines_adapters/common/run_status.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/common/time.hpp"

namespace vti::baselines {

Trajectory finalize_trajectory(Trajectory poses, const std::vector<int64_t>& frame_stamps, double snap_tolerance_ms) {
  const int64_t tol = static_cast<int64_t>(std::llround(snap_tolerance_ms * 1e6));
  if (!frame_stamps.empty()) {
    for (auto& p : poses) {
      auto it = std::lower_bound(frame_stamps.begin(), frame_stamps.end(), p.t_ns);
      int64_t best = -1, best_d = tol + 1;
      if (it != frame_stamps.end() && std::llabs(*it - p.t_ns) < best_d) best = *it, best_d = std::llabs(*it - p.t_ns);
      if (it != frame_stamps.begin() && std::llabs(*(it - 1) - p.t_ns) < best_d) best = *(it - 1), best_d = std::llabs(*(it - 1) - p.t_ns);
      if (best_d <= tol && best >= 0) p.t_ns = best;
    }
  }
  std::stable_sort(poses.begin(), poses.end(), [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  Trajectory out;
  for (const auto& p : poses) {
    if (!out.empty() && out.back().t_ns == p.t_ns)
      out.back() = p;
    else
      out.push_back(p);
  }
  return out;
}

OutputClass classify_output(const Trajectory& poses, const std::vector<int64_t>& frame_stamps,
                            const StatusOptions& options) {
  OutputClass c;
  const int64_t first_frame = frame_stamps.empty() ? (poses.empty() ? 0 : poses.front().t_ns) : frame_stamps.front();
  const int64_t last_frame = frame_stamps.empty() ? (poses.empty() ? 0 : poses.back().t_ns) : frame_stamps.back();
  if (static_cast<int>(poses.size()) < options.min_poses) {
    c.status = RunStatus::kInitFailure;
    c.message = poses.empty() ? "no poses in the output: never initialised"
                              : "only " + std::to_string(poses.size()) + " pose(s) in the output: never initialised";
    return c;
  }
  c.initialised = true;
  c.init_time_s = ns_to_sec(poses.front().t_ns - first_frame);
  c.frames_processed = static_cast<int>(
      std::upper_bound(frame_stamps.begin(), frame_stamps.end(), poses.back().t_ns) - frame_stamps.begin());
  const int64_t max_gap = static_cast<int64_t>(std::llround(options.max_gap_s * 1e9));
  for (size_t k = 1; k < poses.size(); ++k) {
    if (poses[k].t_ns - poses[k - 1].t_ns > max_gap) {
      c.status = RunStatus::kTrackingFailure;
      c.tracking_lost = true;
      c.lost_time_s = ns_to_sec(poses[k - 1].t_ns - first_frame);
      c.message = "output has a " + std::to_string(ns_to_sec(poses[k].t_ns - poses[k - 1].t_ns)) +
                  " s gap after t = " + std::to_string(*c.lost_time_s) + " s: tracking lost";
      return c;
    }
  }
  const int64_t end_tol = static_cast<int64_t>(std::llround(options.end_tolerance_s * 1e9));
  if (last_frame - poses.back().t_ns > end_tol) {
    c.status = RunStatus::kTrackingFailure;
    c.tracking_lost = true;
    c.lost_time_s = ns_to_sec(poses.back().t_ns - first_frame);
    c.message = "output ends at t = " + std::to_string(*c.lost_time_s) + " s, " +
                std::to_string(ns_to_sec(last_frame - poses.back().t_ns)) + " s before the last frame: tracking lost";
    return c;
  }
  c.status = RunStatus::kOk;
  c.message = std::to_string(poses.size()) + " poses";
  return c;
}

}  // namespace vti::baselines
