// vti eval: ATE/RTE of one estimate against ground truth, evo-exact (see eval/evaluate.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/vti/commands.hpp"
#include "eval/figures.hpp"
#include "eval/plot.hpp"
#include "eval/run_eval.hpp"

namespace vti::cli {

namespace {
struct EvalArgs {
  std::string gt, est, run, out, plot_prefix, config_file;
  eval::EvalOptions options;
  std::string align = "se3", delta_unit = "m";  ///< the flags' words, parsed into options
  bool json = false;
};

int run_eval(const EvalArgs& a) {
  eval::EvalOptions opts = a.options;
  opts.validate();
  if (!a.run.empty()) {
    // Run folder mode: evaluates <run>/trajectory.tum and writes <run>/eval.json.
    const auto r = eval::evaluate_run(a.run, a.gt, opts);
    const auto j = r.to_json();
    if (a.json) std::printf("%s\n", j.dump(2).c_str());
    else if (r.evaluated) std::printf("%s", r.result->summary().c_str());
    else std::printf("run %s: status %s, not evaluated%s%s\n", a.run.c_str(), to_string(r.status.status),
                     r.error.empty() ? "" : ": ", r.error.c_str());
    std::fprintf(stderr, "wrote %s/eval.json\n", a.run.c_str());
    if (!a.out.empty()) config::write_json_file(a.out, j);
    return 0;
  }
  require(!a.est.empty(), "--est FILE (or --run DIR) is required", {"", 0, "--est"});
  const eval::EvalResult r = eval::evaluate_files(a.gt, a.est, opts);
  const auto j = r.to_json();
  if (a.json) std::printf("%s\n", j.dump(2).c_str());
  else std::printf("%s", r.summary().c_str());
  if (!a.out.empty()) config::write_json_file(a.out, j);
  if (!a.plot_prefix.empty()) {
    const std::vector<eval::MethodTrack> tracks = {{std::filesystem::path(a.est).stem().string(), &r}};
    eval::LoadOptions lo;
    lo.allow_duplicate_stamps = true;
    const auto gt = eval::load_trajectory(a.gt, lo);
    eval::write_png(a.plot_prefix + "_trajectories.png", eval::plot_top_view("top view after alignment", gt, tracks));
    eval::write_png(a.plot_prefix + "_ate_trans.png", eval::plot_error_over_time("ATE translation error", gt, tracks));
  }
  return 0;
}
}  // namespace

void add_eval_command(CLI::App& app, Action* action) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval", "ATE/RTE of an estimate against ground truth (evo-compatible)");
  cmd->add_option("--gt", args->gt, "ground truth: TUM (seconds) or ASL state_groundtruth CSV (ns)")->required();
  cmd->add_option("--est", args->est, "estimate: TUM or ASL");
  cmd->add_option("--run", args->run, "run folder: evaluates <DIR>/trajectory.tum and writes <DIR>/eval.json");
  cmd->add_option("--delta", args->options.delta, "RTE pair distance (default 1)");
  cmd->add_option("--delta-unit", args->delta_unit, "m (travelled path) or f (frames)")
      ->check(CLI::IsMember({"m", "f"}));
  cmd->add_option("--align", args->align, "se3 (default) | sim3 | posyaw | none")
      ->check(CLI::IsMember({"se3", "sim3", "posyaw", "none"}));
  cmd->add_option("--max-diff", args->options.max_diff_s, "association max |dt| in s (default 0.01)");
  cmd->add_option("--offset", args->options.offset_s, "time offset added to the estimate in s (default 0)");
  cmd->add_flag("--all-pairs", args->options.all_pairs, "RTE over all pairs at distance delta, not consecutive");
  cmd->add_option("--config", args->config_file, "JSON file with eval options (flags given later still apply)");
  cmd->add_flag("--json", args->json, "print one JSON object");
  cmd->add_option("--out", args->out, "also write the JSON to FILE");
  cmd->add_option("--plot", args->plot_prefix, "write PREFIX_trajectories.png and PREFIX_ate_trans.png");
  cmd->callback([action, args, cmd] {
    *action = [args, cmd]() -> int {
      EvalArgs a = *args;
      a.options.align = eval::parse_align_mode(a.align, "--align");
      a.options.delta_unit = eval::parse_delta_unit(a.delta_unit, "--delta-unit");
      if (!a.config_file.empty()) {
        // File first, then command-line flags that were actually given on top.
        eval::EvalOptions from_file = config::load_file<eval::EvalOptions>(a.config_file);
        if (cmd->count("--delta")) from_file.delta = a.options.delta;
        if (cmd->count("--delta-unit")) from_file.delta_unit = a.options.delta_unit;
        if (cmd->count("--align")) from_file.align = a.options.align;
        if (cmd->count("--max-diff")) from_file.max_diff_s = a.options.max_diff_s;
        if (cmd->count("--offset")) from_file.offset_s = a.options.offset_s;
        if (cmd->count("--all-pairs")) from_file.all_pairs = a.options.all_pairs;
        a.options = from_file;
      }
      return run_eval(a);
    };
  });
}

}  // namespace vti::cli
