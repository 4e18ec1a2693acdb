#include "eval/map/map_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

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
  d.coloured.resize(d.points.size());
  for (size_t i = 0; i < d.points.size(); ++i) d.coloured[i] = d.points[i].modality == Modality::kRgb;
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
  for (size_t i = 0; i < run.points.size(); ++i) {
    const auto& r = run.points[i];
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
    p.rgb = r.rgb;
    p.has_rgb = run.coloured[i] != 0;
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

size_t colour_from_rgb_camera(const io::Dataset& ds, const std::string& rgb_label, RunData* run) {
  if (!run->calib.has_camera(rgb_label) || !ds.calibration().has_camera(rgb_label)) return 0;
  const CameraCalibration& rgb = run->calib.camera(rgb_label);
  std::map<Timestamp, size_t> frame_of;
  const auto& frames = ds.frames(rgb_label);
  for (size_t i = 0; i < frames.size(); ++i) frame_of[frames[i].t_ns] = i;
  std::map<Timestamp, std::vector<size_t>> by_stamp;
  for (size_t i = 0; i < run->points.size(); ++i)
    if (run->points[i].modality == Modality::kThermal && frame_of.count(run->points[i].t_ns))
      by_stamp[run->points[i].t_ns].push_back(i);
  size_t n = 0;
  for (const auto& [t, ids] : by_stamp) {
    const cv::Mat img = ds.read_frame(rgb_label, frame_of[t]);
    if (img.depth() != CV_8U) continue;
    for (size_t i : ids) {
      auto& r = run->points[i];
      const CameraCalibration& host = run->calib.camera("cam" + std::to_string(r.camera));
      const Vec3 ray((r.uv.x() - host.model.cx) / host.model.fx, (r.uv.y() - host.model.cy) / host.model.fy, 1.0);
      const Vec3 p_rgb = rgb.T_b_c.inverse() * (host.T_b_c * (ray / r.inv_depth));
      Vec2 uv;
      if (!rgb.model.project(p_rgb, &uv) || !rgb.model.in_image(uv)) continue;
      const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
      if (img.channels() == 3) {
        const cv::Vec3b bgr = img.at<cv::Vec3b>(y, x);
        r.rgb = {bgr[2], bgr[1], bgr[0]};
      } else {
        const uint8_t g = img.at<uint8_t>(y, x);
        r.rgb = {g, g, g};
      }
      run->coloured[i] = 1;
      ++n;
    }
  }
  return n;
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
