#pragma once
// Hand-made run folders (status.json, eval.json, stats.json) for the tables and claims tests.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/config/config.hpp"

namespace vti::eval::test_tree {

/// <root>/<config>/<folder>/ with the given status and, for "ok", the four RMSE values.
inline void make_run(const std::string& root, const std::string& config, const std::string& folder,
                     const std::string& status, double ate_rot, double ate_trans, double rte_rot, double rte_trans,
                     nlohmann::json extra_status = {}, const std::string& mode = "") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(root) / config / folder;
  fs::create_directories(dir);
  nlohmann::json st = {{"status", status}, {"initialised", status != "IF"}, {"tracking_lost", status == "TF"},
                       {"sequence", folder}, {"config", config},           {"message", ""}};
  for (auto& [k, v] : extra_status.items()) st[k] = v;
  config::write_json_file((dir / "status.json").string(), st);
  nlohmann::json ev = {{"status", status}, {"evaluated", status == "ok"}};
  if (status == "ok") {
    ev.update({{"ate_rot_rmse_deg", ate_rot}, {"ate_trans_rmse_m", ate_trans}, {"rte_rot_rmse_deg", rte_rot},
               {"rte_trans_rmse_m", rte_trans}, {"n_matched_poses", 500}, {"n_rte_pairs", 90}, {"delta", 1.0},
               {"delta_unit", "m"}, {"align", "se3"}});
  }
  config::write_json_file((dir / "eval.json").string(), ev);
  nlohmann::json lat = {{"count", 100}, {"mean_ms", 10.0}, {"median_ms", 9.0}, {"p95_ms", 20.0}, {"max_ms", 30.0}, {"min_ms", 1.0}};
  nlohmann::json stats = {{"latency", {{"preprocess", lat}, {"frontend_tracking", lat}}}, {"fps", 25.0}, {"wall_s", 10.0}};
  if (!mode.empty()) stats["mode"] = mode;
  config::write_json_file((dir / "stats.json").string(), stats);
}

/// An ok run with the same value for the ATE translation and the other metrics derived from it.
inline void make_ok(const std::string& root, const std::string& config, const std::string& folder, double ate_trans,
                    double ate_rot = 1.0) {
  make_run(root, config, folder, "ok", ate_rot, ate_trans, 0.5, ate_trans / 10);
}

}  // namespace vti::eval::test_tree
