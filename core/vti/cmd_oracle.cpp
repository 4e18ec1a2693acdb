// vti oracle: the estimator's measurement models (IMU factor, static stereo, direct alignment)
// evaluated at the sequence's ground truth (eval/oracle/oracle.hpp). A diagnostic, not a run.
#include <cstdio>

#include "core/common/error.hpp"
#include "core/common/source_dir.hpp"
#include "core/config/config.hpp"
#include "eval/oracle/oracle.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_oracle_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("oracle", "Evaluate the estimator's measurement models at the ground truth");
  struct Args {
    std::string sequence, config, config_dir = vti::source_dir() + "/configs", json_out;
    estimator::OracleOptions o;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--sequence", a->sequence, "sequence folder with ground truth and depth")->required();
  cmd->add_option("--config", a->config, "config name in configs/ (e.g. stereo-tir) or a JSON file")->required();
  cmd->add_option("--config-dir", a->config_dir, "where config names are looked up");
  cmd->add_option("--imu-interval", a->o.imu_interval_s, "preintegration interval [s]");
  cmd->add_option("--depth-stride", a->o.depth_stride, "use every n-th depth frame");
  cmd->add_option("--gap", a->o.frame_gap, "temporal pairs: frames between reference and target");
  cmd->add_option("--points", a->o.max_points, "pixels per frame");
  cmd->add_flag("--stereo-depth", a->o.stereo_depth, "temporal pairs at the stereo-searched depth (as the estimator)");
  cmd->add_option("--destripe", a->o.destripe_px, "remove the TIR column pattern at this scale [px] first");
  cmd->add_option("--json", a->json_out, "write the summary here");
  cmd->callback([action, a] {
    *action = [a]() -> int {
      const auto opts = config::load_file<estimator::EstimatorOptions>(config::resolve_config(a->config, a->config_dir));
      Logger log(LogLevel::kInfo);
      const auto j = estimator::run_oracle(a->sequence, opts, a->o, log);
      if (!a->json_out.empty()) config::write_json_file(a->json_out, j);
      std::printf("%s\n", j.dump(1).c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
