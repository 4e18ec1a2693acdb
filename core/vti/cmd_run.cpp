// vti run: the estimator over one sequence, writing a run folder (ARCHITECTURE.md).
#include <cstdio>

#include "core/common/error.hpp"
#include "core/common/run_status.hpp"
#include "core/estimator/run_sequence.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_run_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("run", "Run the estimator on a sequence and write a run folder");
  auto opts = std::make_shared<estimator::RunOptions>();
  auto mode = std::make_shared<std::string>("blocking");
  auto level = std::make_shared<std::string>("warn");
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("--sequence", opts->sequence_dir, "sequence folder (extended ASL layout)")->required();
  cmd->add_option("--config", opts->config, "config name in configs/ (e.g. stereo-rgb) or a JSON file")->required();
  cmd->add_option("--out", opts->out_dir, "run folder to write")->required();
  cmd->add_option("--mode", *mode, "blocking (deterministic) or realtime (threads, camera-rate input)")
      ->check(CLI::IsMember({"blocking", "realtime"}));
  cmd->add_option("--config-dir", opts->config_dir, "where config names are looked up");
  cmd->add_option("--max-frames", opts->max_frames, "stop after this many frames");
  cmd->add_option("--log-level", *level, "console log level: debug|info|warn|error|off");
  cmd->add_flag("--quiet", *quiet, "no progress bar");
  cmd->callback([action, opts, mode, level, quiet] {
    *action = [opts, mode, level, quiet]() -> int {
      opts->mode = *mode == "realtime" ? estimator::Mode::kRealtime : estimator::Mode::kBlocking;
      opts->console_level = parse_log_level(*level);
      opts->progress = !*quiet;
      const auto s = estimator::run_sequence(*opts);
      std::printf("%s: %d frames, %d poses, %d keyframes, %.1f s (%.1f fps)%s%s\n", to_string(s.status), s.frames,
                  s.poses, s.keyframes, s.wall_s, s.fps, s.message.empty() ? "" : ": ", s.message.c_str());
      // Benchmark figures (the same numbers as stats.json), one line per module.
      for (const char* k : {"preprocess", "frontend_tracking", "keyframe_preprocess", "window_optimisation",
                            "pose_output_period", "pose_latency"}) {
        const auto& j = s.stats["latency"][k];
        if (j.value("count", 0) == 0) continue;  // e.g. pose_latency in blocking mode
        std::printf("  %-20s n=%-6d mean %7.2f ms  median %7.2f ms  p95 %7.2f ms  max %7.2f ms\n", k,
                    j.value("count", 0), j.value("mean_ms", 0.0), j.value("median_ms", 0.0), j.value("p95_ms", 0.0),
                    j.value("max_ms", 0.0));
      }
      std::printf("  fps %.2f  peak_rss_mb %.1f  mode %s\n", s.stats.value("fps", 0.0), s.stats.value("peak_rss_mb", 0.0),
                  s.stats.value("mode", "").c_str());
      return s.status == RunStatus::kCrashed ? 1 : 0;
    };
  });
}

}  // namespace vti::cli
