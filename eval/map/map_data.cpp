#include "eval/map/map_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/common/error.hpp"
#include "core/io/kalibr.hpp"
#include "core/io/tum.hpp"
#include "eval/alignment.hpp"

namespace fs = std::filesystem;

namespace vti::map {

RunData load_run(const std::string& run_dir) {
  require(fs::is_directory(run_dir), "run folder not found", {run_dir, 0, "--run"});
  const fs::path run(run_dir);
  const fs::path ply = run / "points.ply";
  require(fs::is_regular_file(ply), "no points.ply: the run has no map export (written by vti run)", {ply.string()});
  RunData d;
  d.points = io::read_map_points_ply(ply.string());
  require(!d.points.empty(), "no points: the run exported an empty map", {ply.string()});
  const fs::path cam = run / "calibration" / "camchain-imucam.yaml", imu = run / "calibration" / "imu.yaml";
  require(fs::is_regular_file(cam), "missing run calibration", {cam.string()});
  d.calib = io::read_kalibr(cam.string(), imu.string());
  const fs::path traj = run / "trajectory.tum";
  require(fs::is_regular_file(traj), "missing trajectory", {traj.string()});
  io::TumReadOptions to;
  to.allow_empty = true;
  d.trajectory = io::read_tum(traj.string(), to);
  return d;
}

std::vector<ColouredPoint> thermal_points(const RunData& run, double max_depth_m, bool* calibrated, size_t* too_far) {
  std::vector<ColouredPoint> out;
  int with = 0, without = 0;
  *too_far = 0;
  for (const auto& r : run.points) {
    if (r.modality != Modality::kThermal) continue;
    if (!(r.inv_depth * max_depth_m >= 1.0)) {
      ++*too_far;
      continue;
    }
    const std::string label = "cam" + std::to_string(r.camera);
    require(run.calib.has_camera(label), "a point's host camera '" + label + "' is not in the run calibration",
            {"calibration/camchain-imucam.yaml", 0, label});
    const CameraCalibration& c = run.calib.camera(label);
    const int mask = c.bit_depth < 16 ? (1 << c.bit_depth) - 1 : 0xFFFF;
    const double counts = r.counts & mask;
    ColouredPoint p;
    p.p = r.p_w;
    p.counts = static_cast<float>(counts);
    if (c.radiometric) {
      ++with;
      const double t = c.radiometric->temperature_k(counts);
      if (!std::isfinite(t)) continue;  // counts outside the Planck model's range (saturated, dead pixel)
      p.temperature_k = static_cast<float>(t);
    } else {
      ++without;
    }
    out.push_back(p);
  }
  require(with == 0 || without == 0, "TIR cameras with and without a radiometric block: temperatures and counts "
                                     "cannot share one map", {"calibration/camchain-imucam.yaml", 0, "radiometric"});
  *calibrated = with > 0;
  return out;
}

GroundTruth::GroundTruth(std::vector<GroundTruthState> states) : s_(std::move(states)) {
  require(s_.size() >= 2, "ground truth has fewer than 2 poses", {"", 0, "state_groundtruth_estimate0"});
}

bool GroundTruth::covers(Timestamp t) const { return t >= s_.front().t_ns && t <= s_.back().t_ns; }

SE3 GroundTruth::T_w_b(Timestamp t) const {
  auto it = std::lower_bound(s_.begin(), s_.end(), t, [](const GroundTruthState& s, Timestamp v) { return s.t_ns < v; });
  if (it == s_.begin()) return s_.front().T_w_b;
  if (it == s_.end()) return s_.back().T_w_b;
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (b.t_ns == t) return b.T_w_b;
  const double f = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  const Vec3 p = (1 - f) * a.T_w_b.translation() + f * b.T_w_b.translation();
  return SE3(a.T_w_b.so3().slerp(f, b.T_w_b.so3()), p);
}

SE3 align_estimate_to_truth(const Trajectory& est, const GroundTruth& gt) {
  std::vector<Vec3> x, y;
  for (const auto& p : est)
    if (gt.covers(p.t_ns)) {
      x.push_back(p.T_w_b.translation());
      y.push_back(gt.T_w_b(p.t_ns).translation());
    }
  if (x.size() < 3) return SE3();
  try {
    const eval::Alignment a = eval::umeyama(x, y, false);
    return SE3(a.R, a.t);
  } catch (const Error&) {
    return SE3();  // a degenerate (straight, short) track: drawn unaligned
  }
}

}  // namespace vti::map
