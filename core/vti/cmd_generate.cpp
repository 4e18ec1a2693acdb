// vti generate: writes the synthetic sequences. Parsing only; the work is in sequences/.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/vti/commands.hpp"
#include "sequences/calib_sequence.hpp"
#include "sequences/generate.hpp"
#include "sequences/spec.hpp"

namespace vti::cli {

void add_generate_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("generate", "Synthesise the cross-spectral sequences (extended ASL layout)");
  struct Args {
    std::string sequence = "all", profile = "quick", out = "sequences/quick", log_level = "info", effects_off;
    uint64_t seed = 1;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--sequence", args->sequence, "DAY-OUT, NIGHT-OUT, GLARE-OUT, TIR-NOISE-IN, INOUT-TRANS or all; CALIB: the circle-grid "
                  "calibration sequence (not part of all)")
      ->capture_default_str();
  cmd->add_option("--profile", args->profile, "smoke (320x256, ~5 s), quick (640x512, 20-30 m), full (Table I lengths)")
      ->capture_default_str();
  auto* out = cmd->add_option("--out", args->out, "output root; each sequence goes to <out>/<NAME>/");
  cmd->add_option("--seed", args->seed, "random seed: the same seed gives the same bytes")->capture_default_str();
  cmd->add_option("--log-level", args->log_level, "debug|info|warn|error|off")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress bar");
  cmd->add_option("--effects-off", args->effects_off,
                  "comma-separated sensor effects to switch off (all, rgb_motion_blur, tir_thermal_lag, sun_veil, "
                  "flare_ghosts, column_smear, mains_flicker, lamp_spectra)");
  cmd->callback([action, args, out] {
    *action = [args, out]() -> int {
      if (out->count() == 0) args->out = "sequences/" + args->profile;
      Logger log(parse_log_level(args->log_level));
      if (args->sequence == sequences::kCalibSequenceName) {
        require(args->effects_off.empty(), "does not apply to CALIB (a still board under room light)",
                {"", 0, "--effects-off"});
        const auto r = sequences::generate_calib(sequences::calib_profile(args->profile), args->out, args->seed, log,
                                                 args->quiet);
        std::printf("%-13s %5d frame sets  -> %s  (%.1f s wall)\n", sequences::kCalibSequenceName, r.frames,
                    r.path.c_str(), r.wall_s);
        return 0;
      }
      std::vector<std::string> names;
      if (args->sequence == "all") names = sequences::sequence_names();
      else names = {args->sequence};
      double total = 0;
      std::vector<sequences::SequenceSpec> specs;
      for (const auto& n : names) {
        specs.push_back(sequences::sequence_spec(n));  // validates the name before any work
        specs.back().effects.switch_off(args->effects_off);
        sequences::profile_by_name(args->profile, n);
      }
      for (const auto& spec : specs) {
        const std::string& n = spec.name;
        const auto r = sequences::generate(spec, sequences::profile_by_name(args->profile, n), args->out, args->seed,
                                           log, args->quiet);
        total += r.wall_s;
        std::printf("%-13s %5d frames  %6.1f m  %5.1f s  -> %s  (%.1f s wall)\n  figures: %s\n", n.c_str(), r.frames,
                    r.length_m, r.duration_s, r.path.c_str(), r.wall_s, r.figures.dump().c_str());
      }
      std::printf("generated %zu sequence(s) in %.1f s\n", names.size(), total);
      return 0;
    };
  });
}

}  // namespace vti::cli
