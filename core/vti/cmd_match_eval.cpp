// vti match-eval: the cross-spectral matcher against ground-truth depth. Parsing
// only; the work is in eval/matching/match_eval.cpp.
#include <cstdio>
#include <memory>
#include <string>

#include "core/common/log.hpp"
#include "core/config/config.hpp"
#include "eval/matching/match_eval.hpp"
#include "core/vti/commands.hpp"

namespace vti::cli {

void add_match_eval_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("match-eval", "Run the RGB-TIR matcher on a sequence and compare with its GT depth");
  struct Args {
    std::string sequence, out, config, matcher, log_level = "info";
    matching::MatchEvalOptions eval;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--sequence", args->sequence, "sequence folder (extended ASL layout with mav0/depth/cam0)")
      ->required();
  cmd->add_option("--out", args->out,
                  "output folder for match_eval.json, match_priors.csv, match_eval.png (the pair with the most priors) and "
                  "match_eval_pairs.png (priors per pair along the sequence)")
      ->required();
  cmd->add_option("--every", args->eval.every, "use every Nth pair among the frames with GT depth")->capture_default_str();
  cmd->add_option("--first-pair", args->eval.first_pair, "start at this pair among the frames with GT depth (0-based)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-pairs", args->eval.max_pairs, "stop after this many pairs (0 = all)")->capture_default_str();
  cmd->add_option("--config", args->config, "matching config (JSON, may extend another); default: in-code defaults");
  cmd->add_option("--matcher", args->matcher, "override the configured matcher name (a registry name: cpu-ngf2)");
  cmd->add_option("--log-level", args->log_level, "debug|info|warn|error|off")->capture_default_str();
  cmd->add_flag("--quiet", args->eval.quiet, "no progress bar");
  cmd->callback([action, args] {
    *action = [args]() -> int {
      Logger log(parse_log_level(args->log_level));
      matching::MatchingOptions options;
      if (!args->config.empty()) options = config::load_file<matching::MatchingOptions>(args->config);
      if (!args->matcher.empty()) options.matcher = args->matcher;
      const auto j = matching::run_match_eval(args->sequence, args->out, options, args->eval, log);
      std::printf("%s/match_eval.json: priors_per_pair_median=%s prior_inlier_rate=%s median_rel_depth_error=%s "
                  "latency_ms_median=%s\n",
                  args->out.c_str(), j["priors_per_pair_median"].dump().c_str(), j["prior_inlier_rate"].dump().c_str(),
                  j["median_rel_depth_error"].dump().c_str(), j["latency_ms_median"].dump().c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
