#pragma once
// A results tree <DIR>/<config>/<sequence>/{eval.json, status.json, stats.json}, gathered into
// typed records. Every missing or malformed file becomes a warning (and is counted): nothing is
// dropped silently.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/run_status.hpp"
#include "eval/groups.hpp"

namespace vti::eval {

/// File that write_report leaves in its output folder; gather_results skips folders holding it,
/// so results/<profile>/tables is never mistaken for a configuration.
constexpr const char* kTablesMarker = ".vti-tables";
/// File that marks results/<profile>/runtime (the real-time runs of the runtime table): not a
/// configuration; `vti tables` reads it for the runtime table only.
constexpr const char* kRuntimeMarker = ".vti-runtime";


/// One run as the tables see it.
struct RunRecord {
  std::string config, sequence, dir;  ///< sequence: without the seed suffix (eval/seeds.hpp)
  uint64_t seed = 1;                  ///< the seed the sequence was generated with
  RunStatus status = RunStatus::kNotAvailable;
  std::string method, group, label;
  bool has_metrics = false;
  double ate_rot_deg = 0, ate_trans_m = 0, rte_rot_deg = 0, rte_trans_m = 0;
  size_t n_matched_poses = 0, n_rte_pairs = 0;
  double delta = 0;
  std::string delta_unit, align;
  std::string gt_path, est_path;
  nlohmann::json eval;                 ///< eval.json as read (empty when missing)
  std::optional<nlohmann::json> stats;  ///< stats.json when present and valid
  std::string note;                     ///< why a status-ok run has no metrics

  /// The cell text for a metric: the number, or the status word (TF, IF, crash, timeout, n/a).
  std::string status_cell() const;
};

struct ResultsSet {
  std::vector<RunRecord> runs;
  std::vector<std::string> warnings;  ///< one per missing/malformed file or unusable run
  /// The first run of (config, sequence), any seed; nullptr when none.
  const RunRecord* find(const std::string& config, const std::string& sequence) const;
  /// Every seed's run of (config, sequence), in seed order.
  std::vector<const RunRecord*> find_all(const std::string& config, const std::string& sequence) const;
  std::vector<std::string> sequences() const;  ///< paper order first
};

/// Reads every <dir>/<config>/<sequence>/ folder. Throws only when `dir` is not a directory.
ResultsSet gather_results(const std::string& dir, GroupRegistry& registry);

}  // namespace vti::eval
