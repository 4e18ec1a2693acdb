#pragma once
// Runs the estimator over a sequence on disk and writes the run folder (ARCHITECTURE.md, "Run
// folder"). `vti run` is a thin wrapper; the benchmark harness may call run_sequence directly.
#include <nlohmann/json.hpp>
#include <string>

#include "core/common/log.hpp"
#include "core/common/run_status.hpp"
#include "core/estimator/estimator.hpp"
#include "core/common/source_dir.hpp"

namespace vti::estimator {

struct RunOptions {
  std::string sequence_dir;
  std::string config;        ///< name ("stereo-rgb") or path
  std::string config_dir = vti::source_dir() + "/configs";
  std::string out_dir;
  Mode mode = Mode::kBlocking;
  bool progress = true;
  int max_frames = -1;       ///< stop after this many frames (-1: all)
  LogLevel console_level = LogLevel::kWarn;
};

struct RunSummary {
  RunStatus status = RunStatus::kOk;  ///< ok, TF, IF or crashed
  int frames = 0;
  int poses = 0;
  int keyframes = 0;
  int dropped_frames = 0;  ///< frame sets skipped because camera 0's image was unreadable
  int dropped_images = 0;  ///< unreadable images (missing, corrupt, wrong size), all cameras
  double wall_s = 0;
  double fps = 0;
  std::string message;
  nlohmann::json stats;      ///< the stats.json content
};

/// Throws vti::Error for bad input (missing sequence, bad config); estimator failures are
/// reported in the status, not thrown.
RunSummary run_sequence(const RunOptions& options);

/// Peak resident set size of this process in MiB (VmHWM from /proc/self/status), 0 if unknown.
double peak_rss_mb();

}  // namespace vti::estimator
