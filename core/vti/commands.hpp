#pragma once
// Every `vti` subcommand is added by one function, defined in its own cmd_<name>.cpp in this
// folder. Each file only parses arguments and calls its module's library: mains stay thin.
#include <CLI/CLI.hpp>
#include <functional>

namespace vti::cli {

/// A subcommand's body. Throws vti::Error on bad input; returns the process exit code.
using Action = std::function<int()>;

/// Adds the subcommand to `app`; `*action` is set to its body when the subcommand is chosen.
void add_version_command(CLI::App& app, Action* action);
void add_generate_command(CLI::App& app, Action* action);    // sequences
void add_perturb_command(CLI::App& app, Action* action);     // sequences
void add_eval_command(CLI::App& app, Action* action);        // eval
void add_tables_command(CLI::App& app, Action* action);      // eval
void add_srw_map_command(CLI::App& app, Action* action);     // srw
void add_landscape_command(CLI::App& app, Action* action);   // srw
void add_run_command(CLI::App& app, Action* action);         // estimator
void add_match_eval_command(CLI::App& app, Action* action);  // matching
void add_bench_command(CLI::App& app, Action* action);       // benchmark harness
void add_baseline_command(CLI::App& app, Action* action);    // baseline adapters
void add_oracle_command(CLI::App& app, Action* action);      // estimator diagnostics
void add_map_command(CLI::App& app, Action* action);         // eval/map: the 3D map of a run
void add_import_bag_command(CLI::App& app, Action* action);  // bag: ROS1 bag -> sequence
void add_export_bag_command(CLI::App& app, Action* action);  // bag: sequence -> ROS1 bag
void add_calibrate_command(CLI::App& app, Action* action);   // eval/calib: rig calibration

}  // namespace vti::cli
