#pragma once
// The library API the harness calls: run one external system on one sequence in one set-up and
// leave the same run folder `vti run` writes (ARCHITECTURE.md), so eval and tables treat it
// like our own runs.
//
//   auto opts = baselines::load_options(baselines::default_options_path());
//   auto r = baselines::run_baseline("vins-fusion", baselines::Setup::kStereoTir, seq, run_dir, opts, {}, log);
//   // r.status: a vti::RunStatus
#include <string>
#include <vector>

#include "baselines_adapters/baseline.hpp"
#include "baselines_adapters/options.hpp"
#include "core/common/log.hpp"
#include "core/common/run_status.hpp"

namespace vti::baselines {

/// One (system, set-up) pair the paper's tables have a cell for.
struct BaselineJob {
  std::string name;    ///< registry key, e.g. "orbslam3"
  std::string method;  ///< e.g. "ORB-SLAM3"
  Setup setup;
  std::string group;   ///< e.g. "Stereo TIR"
};

/// Every supported pair, in table order.
std::vector<BaselineJob> list_jobs();

/// configs/baselines.json of the source tree (or of the working directory if it has one).
std::string default_options_path();
/// Loads options onto the built-in defaults; an empty path gives the defaults.
BaselinesOptions load_options(const std::string& path);

struct RunOverrides {
  std::string binary;     ///< wins over $VTI_<NAME>_BINARY and the config
  double timeout_s = 0;   ///< > 0 replaces the config's timeout
  std::string command;    ///< non-empty replaces the command template
};

struct BaselineResult {
  RunStatus status = RunStatus::kNotAvailable;  ///< status.json "status"
  std::string message;
  std::string method, group;
  int frames_processed = 0;
  size_t poses = 0;
  std::string run_dir;
};

/// The environment variable that names a system's binary: VTI_OKVIS2_BINARY, VTI_VINS_FUSION_BINARY, ...
std::string binary_env_var(const std::string& name);

/// Runs the job and writes <run_dir>/{trajectory.tum, status.json, stats.json, config.json,
/// calibration/, log.txt, work/}. Bad arguments (unknown name, unsupported set-up, unreadable
/// sequence) throw vti::Error; everything that goes wrong with the system itself is a status.
BaselineResult run_baseline(const std::string& name, Setup setup, const std::string& sequence_dir,
                            const std::string& run_dir, const BaselinesOptions& options,
                            const RunOverrides& overrides = {}, Logger& log = Logger::silent());

}  // namespace vti::baselines
