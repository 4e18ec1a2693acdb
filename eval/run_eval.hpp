#pragma once
// Evaluation of one run folder (ARCHITECTURE.md "Run folder"): reads status.json and
// trajectory.tum, evaluates against ground truth when the run is "ok", and writes eval.json with
// the run's status, so that TF/IF/crashed runs reach the tables as such and never as numbers.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "eval/evaluate.hpp"
#include "eval/run_status.hpp"

namespace vti::eval {

struct RunEvaluation {
  std::string run_dir, gt_path, est_path;
  StatusRecord status;
  bool evaluated = false;        ///< metrics present
  std::string error;             ///< why not evaluated ("" when evaluated or not ok)
  EvalOptions options;
  std::optional<EvalResult> result;  ///< set only when evaluated

  /// eval.json: {"status", "run_status", "evaluated", "error", "run_dir", "gt", "est", "options",
  /// ...the EvalResult keys when evaluated}.
  nlohmann::json to_json() const;
};

/// Evaluates <run_dir>/<est_name> against `gt_path` and writes <run_dir>/eval.json.
/// - status.json missing: status "crashed" (the run never finished), not evaluated.
/// - status other than "ok": not evaluated, the status is kept (TF, IF, crashed, timeout, n/a).
/// - "ok" but the evaluation fails (missing trajectory, too few matches, too little coverage):
///   not evaluated, `error` holds the message.
/// Malformed status.json is a vti::Error (the harness should see it, not hide it).
RunEvaluation evaluate_run(const std::string& run_dir, const std::string& gt_path, const EvalOptions& options = {},
                           const std::string& est_name = "trajectory.tum");

}  // namespace vti::eval
