// vti landscape: photometric residual landscape over a yaw perturbation (paper Fig. 8), for
// RGB-only, TIR-only, naive RGB+TIR and SRW-weighted RGB+TIR. Writes landscape.csv,
// landscape.json (argmin_deg, curvature, half_width_deg per curve) and landscape.png.
#include <cstdio>
#include <memory>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/config/config.hpp"
#include "core/vti/commands.hpp"
#include "eval/landscape/landscape_dataset.hpp"
#include "eval/landscape/landscape_output.hpp"
#include "eval/landscape/synthetic_pair.hpp"

namespace vti::cli {

namespace {

struct LandscapeArgs {
  std::string sequence, out, config_file;
  bool synthetic = false, tir_noise = false;
  landscape::LandscapeOptions options;
};

int run(const LandscapeArgs& a, CLI::App* cmd) {
  landscape::LandscapeOptions opt = a.options;
  if (!a.config_file.empty()) {
    opt = config::load_file<landscape::LandscapeOptions>(a.config_file);
    if (cmd->count("--pairs")) opt.pairs = a.options.pairs;
    if (cmd->count("--yaw-range")) opt.yaw_range_deg = a.options.yaw_range_deg;
    if (cmd->count("--steps")) opt.steps = a.options.steps;
    if (cmd->count("--gap")) opt.frame_gap = a.options.frame_gap;
  }
  require(opt.steps % 2 == 1, "--steps must be odd so that zero perturbation is sampled", {"", 0, "--steps"});
  Logger log;
  nlohmann::json j;
  if (a.synthetic) {
    landscape::SyntheticPairOptions so;
    so.tir_noise_only = a.tir_noise;
    std::vector<landscape::PairInput> pairs;
    for (int i = 0; i < opt.pairs; ++i) {
      so.seed = 1 + i;
      pairs.push_back(landscape::make_synthetic_pair(so));
    }
    j = landscape::write_landscape(landscape::sweep(pairs, opt), a.out,
                                   a.tir_noise ? "synthetic wall, TIR = sensor noise only" : "synthetic wall",
                                   {{"synthetic", true}, {"tir_noise_only", a.tir_noise},
                                    {"options", config::to_json(opt)}});
  } else {
    require(!a.sequence.empty(), "--sequence DIR (or --synthetic) is required", {"", 0, "--sequence"});
    j = landscape::run_landscape(a.sequence, a.out, opt, log);
  }
  for (const auto& n : landscape::curve_names()) {
    const auto& c = j["curves"][n];
    std::printf("%-6s argmin %+.3f deg  curvature %.4f /deg^2  half-height width %.3f deg  depth %.3f\n", n.c_str(),
                c["argmin_deg"].is_null() ? NAN : c["argmin_deg"].get<double>(),
                c["curvature"].is_null() ? NAN : c["curvature"].get<double>(),
                c["half_width_deg"].is_null() ? NAN : c["half_width_deg"].get<double>(),
                c["depth"].is_null() ? NAN : c["depth"].get<double>());
  }
  std::printf("wrote %s/landscape.csv, landscape.json, landscape.png\n", a.out.c_str());
  return 0;
}

}  // namespace

void add_landscape_command(CLI::App& app, Action* action) {
  auto args = std::make_shared<LandscapeArgs>();
  auto* cmd = app.add_subcommand("landscape", "photometric residual landscape over a yaw perturbation (Fig. 8)");
  cmd->add_option("--sequence", args->sequence, "sequence folder with ground-truth depth (mav0/depth)");
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--pairs", args->options.pairs, "frame pairs spread over the sequence (default 10)")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--yaw-range", args->options.yaw_range_deg, "offsets span [-DEG, DEG] (default 5)")
      ->check(CLI::Range(0.01, 90.0));
  cmd->add_option("--steps", args->options.steps, "number of offsets, odd (default 41)")->check(CLI::Range(3, 2001));
  cmd->add_option("--gap", args->options.frame_gap, "target = host + GAP frames (default 2)")->check(CLI::Range(1, 100));
  cmd->add_option("--config", args->config_file, "JSON with landscape options (flags given still apply)");
  cmd->add_flag("--synthetic", args->synthetic, "use built-in synthetic pairs (textured wall) instead of a sequence");
  cmd->add_flag("--tir-noise", args->tir_noise, "with --synthetic: TIR frames are flat + sensor noise");
  cmd->callback([action, args, cmd] { *action = [args, cmd]() -> int { return run(*args, cmd); }; });
}

}  // namespace vti::cli
