#pragma once
// The paper's reported numbers on its real data (../shared/FACTS.md, section J: Tables II-V), as
// data, keyed by this project's configuration names, so reports can print them beside a run's.
#include <optional>
#include <string>

#include "core/common/run_status.hpp"
#include "eval/groups.hpp"
#include "eval/results.hpp"

namespace vti::eval {

struct PaperCell {
  bool has_value = false;    ///< false: the paper prints a status instead
  RunStatus status = RunStatus::kOk;  ///< TF or IF when has_value is false
  double ate_trans_m = 0, ate_rot_deg = 0, rte_trans_m = 0, rte_rot_deg = 0;
  /// The value of a metric key (ate_trans_rmse_m, ate_rot_rmse_deg, rte_trans_rmse_m,
  /// rte_rot_rmse_deg) or the status word; "" for another key.
  std::string text(const std::string& metric_key, int precision = 3) const;
};

/// The paper's cell for (config, sequence): "cross" is the paper's "Ours", "cross-no-srw" its
/// Table V ablation, baselines as `vti bench` names them ("vins-fusion-stereo-rgb", ...).
std::optional<PaperCell> paper_cell(const std::string& config, const std::string& sequence);

/// The paper's numbers as a results set (one record per cell, TF/IF as statuses), so the tables'
/// own code renders them in the same layout as a run's.
ResultsSet paper_results_set(const GroupRegistry& registry);

}  // namespace vti::eval
