#pragma once
// From a finished system's output to the run-folder status (ARCHITECTURE.md): never
// initialised (IF), tracking lost (TF: output ends early or has a hole), or ok.
#include <optional>
#include <string>
#include <vector>

#include "baselines_adapters/options.hpp"
#include "core/common/run_status.hpp"
#include "core/io/trajectory.hpp"

namespace vti::baselines {

/// Sorted by time, one pose per stamp (the last one written wins: a smoother's update), and
/// stamps within `snap_tolerance_ms` of an input frame replaced by that frame's exact ns (the
/// systems print float seconds; the run folder promises camera stamps).
Trajectory finalize_trajectory(Trajectory poses, const std::vector<int64_t>& frame_stamps, double snap_tolerance_ms);

struct OutputClass {
  RunStatus status = RunStatus::kInitFailure;  ///< ok, TF or IF
  bool initialised = false;
  std::optional<double> init_time_s;  ///< first pose - first input frame
  bool tracking_lost = false;
  std::optional<double> lost_time_s;  ///< last good pose before the loss - first input frame
  int frames_processed = 0;           ///< input frames up to the last pose
  std::string message;
};

OutputClass classify_output(const Trajectory& poses, const std::vector<int64_t>& frame_stamps,
                            const StatusOptions& options);

}  // namespace vti::baselines
