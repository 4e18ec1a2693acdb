#include <filesystem>

#include "eval/bench/bench.hpp"
#include "eval/run_eval.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

void evaluate_job(const Job& job) {
  // The paper evaluates against the LiDAR ground truth, not the exact trajectory.
  const std::string gt = (fs::path(job.sequence_dir) / "mav0" / "lidar_gt" / "data.tum").string();
  eval::evaluate_run(job.run_dir, gt);
}

}  // namespace vti::bench
