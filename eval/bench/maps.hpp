#pragma once
// The benchmark's map figures: per sequence, `vti map` on the best-ATE run (default seed,
// status ok) whose host camera is thermal, copied to results/<profile>/plots/<SEQ>_map.png.
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "eval/bench/job_plan.hpp"

namespace vti::bench {

/// Returns the figures written (paths); failures are logged and skipped.
std::vector<std::string> render_maps(const std::string& vti, const std::vector<Job>& jobs, const std::string& results_dir,
                                     Logger& log);

}  // namespace vti::bench
