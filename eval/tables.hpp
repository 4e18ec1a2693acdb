#pragma once
// Paper-style tables from a gathered results tree:
// - main table: per sequence four rows (ATE Rot (deg), ATE Trans (m), RTE Rot (deg), RTE Trans
//   (m)), columns grouped by sensor configuration; per row the best value in bold and the second
//   underlined (lower is better; compared at the printed precision, ties share the mark);
//   TF/IF/crash/timeout/n/a cells for runs without numbers, "-" where no run exists;
// - SRW ablation table (cross vs its ablations, whichever exist), same layout;
// - runtime table per configuration (mean / median / P95 ms per module) from stats.json;
// - a CSV with every number.
#include <string>
#include <vector>

#include "eval/groups.hpp"
#include "eval/results.hpp"

namespace vti::eval {

struct TableColumn {
  std::string config, group, label;
};

struct MetricTable {
  std::string title;
  std::vector<TableColumn> columns;  ///< sorted by group, then registry order, then name
  std::vector<std::string> sequences;
  std::string protocol;  ///< printed under the table; "" = the evaluation settings of the runs
  bool empty() const { return columns.empty() || sequences.empty(); }
};

struct TableOptions {
  int precision = 3;  ///< decimals printed (and compared for best/second)
  template <class V>
  void visit(V& v) {
    v.field("precision", precision, "decimals printed in tables (best/second compare the printed values)", 0, 9);
  }
};

/// The four metric rows in the paper's order.
struct MetricRow {
  const char* name;   ///< "ATE Rot (deg)"
  const char* key;    ///< "ate_rot_rmse_deg"
  double RunRecord::*field;
};
const std::vector<MetricRow>& metric_rows();

/// Every configuration except the ablation variants (registry entries with main_table false).
MetricTable build_main_table(const ResultsSet& results, const GroupRegistry& registry);
/// Empty when none of the ablation configurations ran.
MetricTable build_ablation_table(const ResultsSet& results);

/// Rank marks for one row: 1 = best, 2 = second, 0 = neither / no number. Values are compared
/// after rounding to `precision` decimals; entries with has_value false are skipped.
std::vector<int> rank_row(const std::vector<double>& values, const std::vector<bool>& has_value, int precision);

std::string render_markdown(const MetricTable& table, const ResultsSet& results, const TableOptions& options);
std::string render_latex(const MetricTable& table, const ResultsSet& results, const TableOptions& options);

/// The five modules of the runtime table: stats.json key and row label.
const std::vector<std::pair<std::string, std::string>>& runtime_modules();
std::string render_runtime_markdown(const ResultsSet& results, const GroupRegistry& registry);
std::string render_runtime_latex(const ResultsSet& results, const GroupRegistry& registry);

/// One row per run with every metric, status and runtime figure.
std::string render_csv(const ResultsSet& results);

/// Escapes LaTeX special characters.
std::string latex_escape(const std::string& text);

}  // namespace vti::eval
