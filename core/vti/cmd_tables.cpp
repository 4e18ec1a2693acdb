// vti tables: paper-style Markdown/LaTeX/CSV tables and figures from a results tree.
#include <cstdio>
#include <memory>

#include "core/common/log.hpp"
#include "core/vti/commands.hpp"
#include "eval/report.hpp"

namespace vti::cli {

void add_tables_command(CLI::App& app, Action* action) {
  struct Args {
    std::string results, out;
    int precision = 3;
    bool no_plots = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("tables", "tables (Markdown, LaTeX, CSV) and plots from <DIR>/<config>/<sequence>/");
  cmd->add_option("--results", args->results, "results tree")->required();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--precision", args->precision, "decimals in tables (default 3)")->check(CLI::Range(0, 9));
  cmd->add_flag("--no-plots", args->no_plots, "skip the figures");
  cmd->callback([action, args] {
    *action = [args]() -> int {
      eval::ReportOptions o;
      o.table.precision = args->precision;
      o.plots = !args->no_plots;
      Logger log(LogLevel::kWarn);
      const auto s = eval::write_report(args->results, args->out, o, eval::GroupRegistry::defaults(), log);
      std::printf("%zu runs (%zu with metrics), %zu warning(s); wrote %zu files to %s\n", s.n_runs, s.n_with_metrics,
                  s.warnings.size(), s.files.size(), args->out.c_str());
      for (const auto& f : s.files) std::printf("  %s\n", f.c_str());
      return 0;
    };
  });
}

}  // namespace vti::cli
