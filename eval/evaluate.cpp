#include "eval/evaluate.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/common/error.hpp"

namespace vti::eval {

void EvalOptions::validate() const {
  require(delta > 0, "delta must be positive", {"", 0, "delta"});
  if (delta_unit == DeltaUnit::kFrames)
    require(std::floor(delta) == delta, fmt::format("delta {} must be an integer for unit f (frames)", delta),
            {"", 0, "delta"});
  require(max_diff_s >= 0, "max_diff_s must not be negative", {"", 0, "max_diff_s"});
}

static std::string range_text(const TimeRange& r) {
  return fmt::format("[{:.6f}, {:.6f}] s (span {:.3f} s)", r.begin_s, r.end_s, r.span_s());
}

EvalResult evaluate(const TrajectoryData& gt, const TrajectoryData& est, const EvalOptions& options) {
  options.validate();
  require(!gt.empty(), "ground truth holds no poses", {gt.path});
  require(!est.empty(), "estimate holds no poses", {est.path});
  EvalResult r;
  r.options = options;
  r.gt_path = gt.path;
  r.est_path = est.path;
  r.gt_format = gt.format;
  r.est_format = est.format;
  r.n_gt_poses = gt.size();
  r.n_est_poses = est.size();
  r.gt_range = {gt.t_begin_s(), gt.t_end_s()};
  r.est_range = {est.t_begin_s(), est.t_end_s()};

  const Association assoc = associate(gt, est, {options.max_diff_s, options.offset_s});
  r.n_matched_poses = assoc.size();
  TrajectoryData gt_m = gt.subset(assoc.gt_ids);
  TrajectoryData est_m = est.subset(assoc.est_ids);
  if (!gt_m.empty()) r.matched_range = {gt_m.t_s.front(), gt_m.t_s.back()};
  r.coverage = r.gt_range.span_s() > 0 ? r.matched_range.span_s() / r.gt_range.span_s() : (gt_m.empty() ? 0.0 : 1.0);

  const std::string context = fmt::format(
      "{} matched poses (of at most {}) within {} s (offset {} s); ground truth {} poses {}, estimate {} poses {}",
      r.n_matched_poses, assoc.max_pairs, options.max_diff_s, options.offset_s, r.n_gt_poses, range_text(r.gt_range),
      r.n_est_poses, range_text(r.est_range));
  if (static_cast<int64_t>(r.n_matched_poses) < options.min_matched_poses)
    throw Error(fmt::format("too few matched poses ({} < {}): {}. Are both files in the same time unit "
                            "(TUM: seconds; ASL: nanoseconds)?",
                            r.n_matched_poses, options.min_matched_poses, context),
                {est.path});
  if (r.coverage < options.min_coverage)
    throw Error(fmt::format("matched poses cover {:.1f}% of the ground-truth span ({}), below {:.0f}%: {}",
                            100.0 * r.coverage, range_text(r.matched_range), 100.0 * options.min_coverage, context),
                {est.path});

  r.alignment = compute_alignment(options.align, est_m.positions(), gt_m.positions());
  apply_alignment(r.alignment, &est_m);

  r.ate_trans_errors = ape_translation(gt_m, est_m);
  r.ate_rot_errors = ape_rotation_deg(gt_m, est_m);
  r.ate_trans_m = compute_stats(r.ate_trans_errors);
  r.ate_rot_deg = compute_stats(r.ate_rot_errors);

  const DeltaUnit unit = options.delta_unit;
  const TrajectoryData& pair_source = options.pairs_from_reference ? gt_m : est_m;
  const IdPairs pairs = unit == DeltaUnit::kFrames
                            ? pairs_by_frames(pair_source.size(), static_cast<size_t>(options.delta), options.all_pairs)
                            : pairs_by_path(pair_source.positions(), options.delta, options.delta * options.rel_delta_tol,
                                            options.all_pairs);
  if (pairs.empty())
    throw Error(fmt::format("RTE: delta = {} {} produced no pose pairs over {} matched poses (the estimate travels "
                            "less than two deltas?): {}",
                            options.delta, delta_unit_name(options.delta_unit), r.n_matched_poses, context),
                {est.path, 0, "delta"});
  r.n_rte_pairs = pairs.size();
  const RelativeErrors rel = rpe(gt_m, est_m, pairs);
  r.rte_trans_m = compute_stats(rel.trans_m);
  r.rte_rot_deg = compute_stats(rel.rot_deg);
  r.gt_matched = std::move(gt_m);
  r.est_aligned = std::move(est_m);
  return r;
}

EvalResult evaluate_files(const std::string& gt_path, const std::string& est_path, const EvalOptions& options) {
  std::vector<std::string> warnings;
  LoadOptions gt_load, est_load;
  gt_load.allow_duplicate_stamps = options.allow_gt_duplicate_stamps;
  est_load.allow_duplicate_stamps = options.allow_est_duplicate_stamps;
  const TrajectoryData gt = load_trajectory(gt_path, gt_load, &warnings);
  const TrajectoryData est = load_trajectory(est_path, est_load, &warnings);
  EvalResult r = evaluate(gt, est, options);
  r.warnings = std::move(warnings);
  return r;
}

nlohmann::json EvalResult::to_json() const {
  nlohmann::json j;
  j["ate_trans_rmse_m"] = ate_trans_m.rmse;
  j["ate_rot_rmse_deg"] = ate_rot_deg.rmse;
  j["rte_trans_rmse_m"] = rte_trans_m.rmse;
  j["rte_rot_rmse_deg"] = rte_rot_deg.rmse;
  j["n_matched_poses"] = n_matched_poses;
  j["n_rte_pairs"] = n_rte_pairs;
  j["delta"] = options.delta;
  j["delta_unit"] = delta_unit_name(options.delta_unit);
  j["align"] = align_mode_name(options.align);
  j["all_pairs"] = options.all_pairs;
  j["pairs_from"] = options.pairs_from_reference ? "reference" : "estimate";
  j["max_diff_s"] = options.max_diff_s;
  j["offset_s"] = options.offset_s;
  j["stats"] = {{"ate_trans_m", ate_trans_m.to_json()},
                {"ate_rot_deg", ate_rot_deg.to_json()},
                {"rte_trans_m", rte_trans_m.to_json()},
                {"rte_rot_deg", rte_rot_deg.to_json()}};
  j["alignment"] = alignment.to_json();
  j["inputs"] = {{"gt", gt_path},           {"est", est_path},
                 {"gt_format", gt_format},  {"est_format", est_format},
                 {"n_gt_poses", n_gt_poses}, {"n_est_poses", n_est_poses}};
  j["time_ranges_s"] = {{"gt", {gt_range.begin_s, gt_range.end_s}},
                        {"est", {est_range.begin_s, est_range.end_s}},
                        {"matched", {matched_range.begin_s, matched_range.end_s}}};
  j["coverage"] = coverage;
  j["warnings"] = warnings;
  return j;
}

static std::string stats_line(const char* name, const ErrorStats& s, const char* unit) {
  return fmt::format("  {:<10} rmse {:.6f}  mean {:.6f}  median {:.6f}  std {:.6f}  min {:.6f}  max {:.6f}  {} (n={})\n",
                     name, s.rmse, s.mean, s.median, s.std, s.min, s.max, unit, s.count);
}

std::string EvalResult::summary() const {
  std::string out;
  out += fmt::format("matched {} poses (gt {}, est {}; max_diff {} s, offset {} s), coverage {:.1f}%\n",
                     n_matched_poses, n_gt_poses, n_est_poses, options.max_diff_s, options.offset_s, 100.0 * coverage);
  out += fmt::format("alignment {}{}\n", align_mode_name(options.align),
                     alignment.mode == AlignMode::kSim3 ? fmt::format(" (scale {:.6f})", alignment.scale) : "");
  for (const auto& w : warnings) out += "warning: " + w + "\n";
  out += "ATE\n";
  out += stats_line("trans", ate_trans_m, "m");
  out += stats_line("rot", ate_rot_deg, "deg");
  out += fmt::format("RTE (delta {} {}, {} pairs, {})\n", options.delta, delta_unit_name(options.delta_unit), n_rte_pairs,
                     options.all_pairs ? "all pairs" : "consecutive");
  out += stats_line("trans", rte_trans_m, "m");
  out += stats_line("rot", rte_rot_deg, "deg");
  return out;
}

}  // namespace vti::eval
