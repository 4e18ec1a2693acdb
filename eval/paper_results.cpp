#include "eval/paper_results.hpp"

#include <fmt/format.h>

#include <vector>

#include "eval/cells.hpp"

namespace vti::eval {

namespace {

struct Row {
  const char* config;
  const char* sequence;
  RunStatus status;  ///< kOk: the numbers below; TF or IF: the paper prints that instead
  double ate_trans, ate_rot, rte_trans, rte_rot;
};
constexpr RunStatus kNumbers = RunStatus::kOk, kTF = RunStatus::kTrackingFailure, kIF = RunStatus::kInitFailure;

// FACTS.md J: ATE trans / rot and RTE trans / rot per column; Table V for cross-no-srw.
const std::vector<Row>& rows() {
  static const std::vector<Row> r = {
      {"dmvio-mono-rgb", "DAY-OUT", kNumbers, 2.483, 6.758, 0.035, 0.515},
      {"dmvio-mono-rgb", "NIGHT-OUT", kTF, 0, 0, 0, 0},
      {"dmvio-mono-rgb", "GLARE-OUT", kNumbers, 3.529, 6.448, 0.058, 0.838},
      {"dmvio-mono-rgb", "INOUT-TRANS", kNumbers, 12.333, 15.294, 0.088, 0.456},
      {"dmvio-mono-rgb", "TIR-NOISE-IN", kIF, 0, 0, 0, 0},
      {"vins-fusion-stereo-rgb", "DAY-OUT", kNumbers, 0.393, 2.440, 0.024, 0.955},
      {"vins-fusion-stereo-rgb", "NIGHT-OUT", kNumbers, 0.422, 2.159, 0.032, 0.691},
      {"vins-fusion-stereo-rgb", "GLARE-OUT", kNumbers, 0.699, 4.297, 0.044, 1.251},
      {"vins-fusion-stereo-rgb", "INOUT-TRANS", kNumbers, 2.214, 2.690, 0.045, 0.719},
      {"vins-fusion-stereo-rgb", "TIR-NOISE-IN", kNumbers, 0.405, 2.993, 0.037, 1.003},
      {"orbslam3-stereo-rgb", "DAY-OUT", kNumbers, 1.310, 2.432, 0.022, 0.434},
      {"orbslam3-stereo-rgb", "NIGHT-OUT", kNumbers, 2.745, 6.648, 0.043, 0.427},
      {"orbslam3-stereo-rgb", "GLARE-OUT", kNumbers, 2.363, 10.144, 0.049, 0.780},
      {"orbslam3-stereo-rgb", "INOUT-TRANS", kNumbers, 5.434, 2.859, 0.050, 0.499},
      {"orbslam3-stereo-rgb", "TIR-NOISE-IN", kNumbers, 0.571, 2.510, 0.021, 0.265},
      {"okvis2-stereo-rgb", "DAY-OUT", kNumbers, 0.659, 2.647, 0.026, 1.402},
      {"okvis2-stereo-rgb", "NIGHT-OUT", kNumbers, 0.635, 2.522, 0.101, 1.373},
      {"okvis2-stereo-rgb", "GLARE-OUT", kNumbers, 1.658, 7.028, 0.062, 1.446},
      {"okvis2-stereo-rgb", "INOUT-TRANS", kNumbers, 1.710, 6.976, 0.047, 1.088},
      {"okvis2-stereo-rgb", "TIR-NOISE-IN", kNumbers, 0.397, 2.712, 0.035, 1.151},
      {"vins-fusion-stereo-tir", "DAY-OUT", kNumbers, 3.676, 5.719, 0.065, 0.686},
      {"vins-fusion-stereo-tir", "NIGHT-OUT", kNumbers, 0.719, 3.451, 0.050, 1.416},
      {"vins-fusion-stereo-tir", "GLARE-OUT", kNumbers, 1.037, 2.270, 0.074, 1.218},
      {"vins-fusion-stereo-tir", "INOUT-TRANS", kNumbers, 2.251, 2.883, 0.045, 0.721},
      {"vins-fusion-stereo-tir", "TIR-NOISE-IN", kNumbers, 6.832, 14.461, 0.172, 1.174},
      {"orbslam3-stereo-tir", "DAY-OUT", kNumbers, 3.567, 7.343, 0.057, 0.422},
      {"orbslam3-stereo-tir", "NIGHT-OUT", kNumbers, 3.545, 5.439, 0.079, 0.392},
      {"orbslam3-stereo-tir", "GLARE-OUT", kNumbers, 2.386, 3.392, 0.062, 0.736},
      {"orbslam3-stereo-tir", "INOUT-TRANS", kNumbers, 6.908, 4.819, 0.048, 0.518},
      {"orbslam3-stereo-tir", "TIR-NOISE-IN", kIF, 0, 0, 0, 0},
      {"okvis2-stereo-tir", "DAY-OUT", kNumbers, 1.921, 3.027, 0.085, 1.281},
      {"okvis2-stereo-tir", "NIGHT-OUT", kNumbers, 1.490, 2.926, 0.111, 1.385},
      {"okvis2-stereo-tir", "GLARE-OUT", kNumbers, 1.893, 9.869, 0.103, 1.355},
      {"okvis2-stereo-tir", "INOUT-TRANS", kNumbers, 85.374, 7.079, 0.432, 1.027},
      {"okvis2-stereo-tir", "TIR-NOISE-IN", kTF, 0, 0, 0, 0},
      {"rovtio-rgb-tir", "DAY-OUT", kTF, 0, 0, 0, 0},
      {"rovtio-rgb-tir", "NIGHT-OUT", kNumbers, 11.466, 9.718, 0.244, 0.456},
      {"rovtio-rgb-tir", "GLARE-OUT", kNumbers, 13.348, 4.638, 0.143, 0.803},
      {"rovtio-rgb-tir", "INOUT-TRANS", kNumbers, 13.282, 7.520, 0.123, 0.522},
      {"rovtio-rgb-tir", "TIR-NOISE-IN", kTF, 0, 0, 0, 0},
      {"cross", "DAY-OUT", kNumbers, 0.234, 2.269, 0.018, 0.506},
      {"cross", "NIGHT-OUT", kNumbers, 0.367, 4.315, 0.031, 0.434},
      {"cross", "GLARE-OUT", kNumbers, 0.419, 2.058, 0.026, 0.810},
      {"cross", "INOUT-TRANS", kNumbers, 1.485, 2.309, 0.033, 0.471},
      {"cross", "TIR-NOISE-IN", kNumbers, 0.896, 4.597, 0.022, 0.335},
      {"cross-no-srw", "DAY-OUT", kNumbers, 0.350, 2.821, 0.019, 0.496},
      {"cross-no-srw", "GLARE-OUT", kNumbers, 0.544, 2.991, 0.029, 0.809},
  };
  return r;
}

}  // namespace

std::string PaperCell::text(const std::string& key, int precision) const {
  if (!has_value) return failure_text(status);
  double v = 0;
  if (key == "ate_trans_rmse_m") v = ate_trans_m;
  else if (key == "ate_rot_rmse_deg") v = ate_rot_deg;
  else if (key == "rte_trans_rmse_m") v = rte_trans_m;
  else if (key == "rte_rot_rmse_deg") v = rte_rot_deg;
  else return "";
  return fmt::format("{:.{}f}", v, precision);
}

std::optional<PaperCell> paper_cell(const std::string& config, const std::string& sequence) {
  for (const auto& r : rows()) {
    if (config != r.config || sequence != r.sequence) continue;
    PaperCell c;
    c.has_value = r.status == RunStatus::kOk;
    c.status = r.status;
    c.ate_trans_m = r.ate_trans;
    c.ate_rot_deg = r.ate_rot;
    c.rte_trans_m = r.rte_trans;
    c.rte_rot_deg = r.rte_rot;
    return c;
  }
  return std::nullopt;
}

ResultsSet paper_results_set(const GroupRegistry& registry) {
  ResultsSet set;
  for (const auto& row : rows()) {
    RunRecord r;
    r.config = row.config;
    r.sequence = row.sequence;
    r.dir = "paper";
    const PaperCell c = *paper_cell(row.config, row.sequence);
    r.has_metrics = c.has_value;
    r.status = c.status;
    r.ate_trans_m = c.ate_trans_m;
    r.ate_rot_deg = c.ate_rot_deg;
    r.rte_trans_m = c.rte_trans_m;
    r.rte_rot_deg = c.rte_rot_deg;
    const ConfigEntry e = registry.lookup(r.config);
    r.group = e.group;
    r.label = e.label;
    set.runs.push_back(std::move(r));
  }
  return set;
}

}  // namespace vti::eval
