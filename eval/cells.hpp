#pragma once
// One table cell over every seed's run of a (configuration, sequence): the mean and spread of the
// runs that have a number, and the statuses of those that do not. A cell ranks (bold/underline)
// and enters a claim only when every seed's run has a number.
#include <string>
#include <vector>

#include "core/common/run_status.hpp"
#include "eval/results.hpp"

namespace vti::eval {

struct CellStats {
  int n_runs = 0;                   ///< run folders (seeds) found
  std::vector<double> values;       ///< one per run with a finite number
  std::vector<RunStatus> failures;  ///< one per run without a number (n/a for an ok run with none)
  double mean = 0;
  double sd = 0;  ///< sample standard deviation (n - 1); 0 with fewer than two values

  bool not_run() const { return n_runs == 0; }
  /// Every run has a number.
  bool complete() const { return n_runs > 0 && static_cast<int>(values.size()) == n_runs; }
  bool several() const { return values.size() > 1; }
};

/// Mean and sample deviation of `values` (both 0 when empty).
CellStats summarise_values(std::vector<double> values);

/// The cell of `field` over the runs of (config, sequence), all seeds.
CellStats cell_stats(const ResultsSet& results, const std::string& config, const std::string& sequence,
                     double RunRecord::*field);

/// The text of a run without a number: TF, IF, crash, timeout, n/a.
std::string failure_text(RunStatus status);

enum class CellMarkup { kMarkdown, kLatex, kPlain };

/// "not run"; "0.234"; "0.234 ± 0.012" (several seeds); "TF" (every seed failed alike; mixed
/// failures joined with "/"); "0.234 (2/3; TF)" (some seeds failed: mean of the others).
std::string cell_text(const CellStats& cell, int precision, CellMarkup markup);

}  // namespace vti::eval
