// vti: the single command-line program. Subcommands live in cmd_<name>.cpp.
#include <cstdio>
#include <exception>

#include "core/common/allocator.hpp"
#include "core/common/error.hpp"
#include "core/vti/commands.hpp"

int main(int argc, char** argv) {
  vti::keep_freed_memory_in_process();  // before any thread: see allocator.hpp
  CLI::App app{"vti: cross-spectral visual-thermal-inertial odometry and its benchmark harness"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for all subcommands");
  vti::cli::Action action;
  vti::cli::add_version_command(app, &action);
  vti::cli::add_generate_command(app, &action);
  vti::cli::add_perturb_command(app, &action);
  vti::cli::add_run_command(app, &action);
  vti::cli::add_eval_command(app, &action);
  vti::cli::add_tables_command(app, &action);
  vti::cli::add_bench_command(app, &action);
  vti::cli::add_srw_map_command(app, &action);
  vti::cli::add_landscape_command(app, &action);
  vti::cli::add_match_eval_command(app, &action);
  vti::cli::add_baseline_command(app, &action);
  vti::cli::add_oracle_command(app, &action);
  vti::cli::add_map_command(app, &action);
  vti::cli::add_import_bag_command(app, &action);
  vti::cli::add_export_bag_command(app, &action);
  vti::cli::add_calibrate_command(app, &action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One clear line on misuse; --help gives the rest.
    std::fprintf(stderr, "vti: error: %s (see 'vti --help')\n", e.what());
    return 2;
  }
  return vti::report_errors("vti", [&] { return action ? action() : 2; });
}
