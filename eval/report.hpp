#pragma once
// `vti tables`: gathers a results tree and writes every table, the CSV, the warnings and the
// figures into one folder.
#include <string>
#include <vector>

#include "core/common/log.hpp"
#include "eval/groups.hpp"
#include "eval/tables.hpp"

namespace vti::eval {

struct ReportOptions {
  TableOptions table;
  bool plots = true;  ///< re-evaluates each run from the paths in its eval.json to draw figures
  template <class V>
  void visit(V& v) {
    v.section("table", table, "table formatting");
    v.field("plots", plots, "draw per-sequence figures (re-evaluates runs from the files named in eval.json)");
  }
};

struct ReportSummary {
  size_t n_runs = 0, n_with_metrics = 0;
  std::vector<std::string> files;     ///< written, relative to the output folder
  std::vector<std::string> warnings;  ///< every missing/malformed input and skipped figure
};

/// Writes results.md/.tex, ablation.md/.tex, runtime.md/.tex, results.csv, landscapes.md (and
/// landscapes.png when <results_dir>/landscapes holds any), claims.md, claims_summary.md,
/// warnings.txt and plots/<sequence>_{trajectories,ate_trans}.png into `out_dir`.
ReportSummary write_report(const std::string& results_dir, const std::string& out_dir, const ReportOptions& options,
                           GroupRegistry registry = GroupRegistry::defaults(), Logger& log = Logger::silent());

}  // namespace vti::eval
