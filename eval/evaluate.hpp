#pragma once
// One evaluation of an estimate against ground truth: associate, validate coverage, align, APE,
// RPE, statistics. The defaults are the paper's protocol (evo, SE(3) alignment without scale,
// RTE over 1 m of travelled path, consecutive pairs chosen on the estimate).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/alignment.hpp"
#include "eval/association.hpp"
#include "eval/metrics.hpp"
#include "eval/stats.hpp"
#include "eval/trajectory_data.hpp"

namespace vti::eval {

struct EvalOptions {
  double max_diff_s = 0.01;
  double offset_s = 0.0;
  AlignMode align = AlignMode::kSE3;
  double delta = 1.0;
  DeltaUnit delta_unit = DeltaUnit::kMeters;
  bool all_pairs = false;
  double rel_delta_tol = 0.1;
  bool pairs_from_reference = false;
  double min_coverage = 0.5;
  int min_matched_poses = 10;
  bool allow_gt_duplicate_stamps = true;
  bool allow_est_duplicate_stamps = false;

  template <class V>
  void visit(V& v) {
    v.field("max_diff_s", max_diff_s, "largest |dt| (s) for a timestamp match (evo --t_max_diff)", 0.0, 10.0);
    v.field("offset_s", offset_s, "time offset (s) added to the estimate's stamps (evo --t_offset)", -1e6, 1e6);
    // The config layer knows string choices; the enums round-trip through their names.
    std::string align_name = align_mode_name(align);
    v.choice("align", align_name, "alignment before APE: se3 (Umeyama, no scale), sim3, posyaw (4-DoF), none",
             {"se3", "sim3", "posyaw", "none"});
    align = parse_align_mode(align_name);
    v.field("delta", delta, "RPE/RTE pair distance, in delta_unit", 1e-9, 1e9);
    std::string unit_name = delta_unit_name(delta_unit);
    v.choice("delta_unit", unit_name, "RPE pair distance unit: m (travelled path) or f (frames)", {"m", "f"});
    delta_unit = parse_delta_unit(unit_name);
    v.field("all_pairs", all_pairs, "RPE: all pairs at distance delta instead of consecutive ones");
    v.field("rel_delta_tol", rel_delta_tol, "RPE all-pairs tolerance, relative to delta (evo default 0.1)", 0.0, 1.0);
    v.field("pairs_from_reference", pairs_from_reference, "choose RPE pairs on the ground truth, not the estimate");
    v.field("min_coverage", min_coverage, "matched span / ground-truth span below which evaluation fails", 0.0, 1.0);
    v.field("min_matched_poses", min_matched_poses, "fewest matched poses for a valid evaluation", 3, 1000000000);
    v.field("allow_gt_duplicate_stamps", allow_gt_duplicate_stamps,
            "tolerate repeated ground-truth stamps with a warning (public TUM ground truth has them; evo keeps them)");
    v.field("allow_est_duplicate_stamps", allow_est_duplicate_stamps,
            "tolerate repeated estimate stamps with a warning (off: an estimator writing them has a bug)");
  }
  /// Throws vti::Error for inconsistent values (e.g. a fractional frame delta).
  void validate() const;
};

struct TimeRange {
  double begin_s = 0, end_s = 0;
  double span_s() const { return end_s - begin_s; }
};

struct EvalResult {
  EvalOptions options;
  std::string gt_path, est_path, gt_format, est_format;
  size_t n_gt_poses = 0, n_est_poses = 0, n_matched_poses = 0, n_rte_pairs = 0;
  TimeRange gt_range, est_range, matched_range;  ///< matched_range on the ground-truth stamps
  double coverage = 0;                            ///< matched_range span / gt_range span
  Alignment alignment;
  ErrorStats ate_trans_m, ate_rot_deg, rte_trans_m, rte_rot_deg;
  std::vector<std::string> warnings;  ///< tolerated input oddities (duplicate ground-truth stamps)

  // Per-pose data for plots (not written to JSON).
  TrajectoryData gt_matched, est_aligned;
  std::vector<double> ate_trans_errors, ate_rot_errors;

  /// The summary keys (ate_trans_rmse_m, ..., align) plus full statistics and inputs.
  nlohmann::json to_json() const;
  /// A few lines for a terminal.
  std::string summary() const;
};

/// Evaluates `est` against `gt`. Throws vti::Error when fewer than min_matched_poses match or
/// the matched span is below min_coverage of the ground truth span; the message states the
/// counts and both time ranges (which also exposes seconds-vs-nanoseconds mix-ups).
EvalResult evaluate(const TrajectoryData& gt, const TrajectoryData& est, const EvalOptions& options = {});

/// Loads both files (TUM or ASL, detected) and evaluates.
EvalResult evaluate_files(const std::string& gt_path, const std::string& est_path, const EvalOptions& options = {});

}  // namespace vti::eval
