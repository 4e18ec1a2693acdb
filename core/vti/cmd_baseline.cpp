// vti baseline: run one external VIO system (OKVIS2, OpenVINS, ORB-SLAM3, VINS-Fusion, DM-VIO,
// ROVTIO) on a sequence and write the run-folder schema of `vti run`. Thin: parses arguments and
// calls baselines::run_baseline.
#include <cstdio>

#include "baselines_adapters/run_baseline.hpp"
#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

namespace {
struct BaselineArgs {
  std::string name, setup, sequence, out, binary, config;
  double timeout_s = 0;
  bool list = false;
  std::string log_level = "info";
};
}  // namespace

void add_baseline_command(CLI::App& app, Action* action) {
  auto args = std::make_shared<BaselineArgs>();
  auto* cmd = app.add_subcommand("baseline", "Run an external VIO system (baseline) on a sequence");
  cmd->add_option("--name", args->name, "okvis2 | openvins | orbslam3 | vins-fusion | dmvio | rovtio");
  cmd->add_option("--setup", args->setup, "stereo-rgb | stereo-tir | mono-rgb | rgb-tir");
  cmd->add_option("--sequence", args->sequence, "sequence folder (extended ASL layout)");
  cmd->add_option("--out", args->out, "run folder to write");
  cmd->add_option("--binary", args->binary, "the system's executable or wrapper (overrides $VTI_<NAME>_BINARY)");
  cmd->add_option("--timeout", args->timeout_s, "wall-clock limit in seconds (overrides the config)");
  cmd->add_option("--config", args->config, "baselines config (default: configs/baselines.json)");
  cmd->add_option("--log-level", args->log_level, "debug | info | warn | error | off");
  cmd->add_flag("--list", args->list, "list the supported (system, set-up) jobs and exit");
  cmd->callback([action, args] {
    *action = [args]() -> int {
      if (args->list) {
        for (const auto& j : baselines::list_jobs())
          std::printf("%-12s %-11s %-12s %s\n", j.name.c_str(), baselines::setup_name(j.setup).c_str(),
                      j.method.c_str(), j.group.c_str());
        return 0;
      }
      for (const auto& [flag, value] : {std::pair<const char*, const std::string*>{"--name", &args->name},
                                        {"--setup", &args->setup},
                                        {"--sequence", &args->sequence},
                                        {"--out", &args->out}})
        require(!value->empty(), std::string(flag) + " is required", {"", 0, flag});
      Logger log(parse_log_level(args->log_level));
      const std::string cfg = args->config.empty() ? baselines::default_options_path() : args->config;
      const auto options = baselines::load_options(cfg);
      baselines::RunOverrides ov;
      ov.binary = args->binary;
      ov.timeout_s = args->timeout_s;
      const auto r = baselines::run_baseline(args->name, baselines::parse_setup(args->setup), args->sequence,
                                             args->out, options, ov, log);
      std::printf("%s %s: %s (%s) -> %s\n", r.method.c_str(), r.group.c_str(), to_string(r.status), r.message.c_str(),
                  r.run_dir.c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
