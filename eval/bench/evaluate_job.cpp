#include <filesystem>

#include "core/config/config.hpp"
#include "eval/bench/bench.hpp"
#include "eval/run_eval.hpp"

namespace fs = std::filesystem;

namespace vti::bench {

void evaluate_job(const Job& job) {
  // The paper evaluates against the LiDAR ground truth, not the exact trajectory.
  const std::string gt = (fs::path(job.sequence_dir) / "mav0" / "lidar_gt" / "data.tum").string();
  eval::RunEvaluation r = eval::evaluate_run(job.run_dir, gt);
  if (r.status.ok() && !r.evaluated) {
    // The run claimed success but its trajectory cannot be evaluated (too short, too few poses,
    // unreadable): for the tables that is a tracking failure, with the reason kept beside it.
    r.status.status = RunStatus::kTrackingFailure;
    r.status.message = "run reported ok but its trajectory could not be evaluated: " + r.error;
    config::write_json_file((fs::path(job.run_dir) / "eval.json").string(), r.to_json());
  }
}

}  // namespace vti::bench
