#include "eval/landscape/landscape_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/common/error.hpp"
#include "core/config/config.hpp"
#include "core/io/image_io.hpp"
#include "eval/landscape/landscape_output.hpp"

namespace fs = std::filesystem;

namespace vti::landscape {

namespace {

constexpr int64_t kMatchTolNs = 2'000'000;  // stamps of one hardware-triggered frame set

// Index of the record whose stamp is within tolerance of t, or -1.
int find_stamp(const std::vector<ImageRecord>& recs, int64_t t) {
  auto it = std::lower_bound(recs.begin(), recs.end(), t,
                             [](const ImageRecord& r, int64_t v) { return r.t_ns < v; });
  int best = -1;
  int64_t best_dt = kMatchTolNs + 1;
  for (auto c : {it, it == recs.begin() ? it : std::prev(it)}) {
    if (c == recs.end()) continue;
    const int64_t dt = std::llabs(c->t_ns - t);
    if (dt < best_dt) {
      best_dt = dt;
      best = static_cast<int>(c - recs.begin());
    }
  }
  return best_dt <= kMatchTolNs ? best : -1;
}

std::string label_of(const Calibration& calib, Modality m, const std::string& fallback) {
  // The fixed rig table: cam0 RGB left, cam2 TIR left; checked against the calibration.
  require(calib.has_camera(fallback), "calibration has no " + fallback);
  require(calib.camera(fallback).modality == m, fallback + " has an unexpected modality in the calibration");
  return fallback;
}

ModalityView make_view(const CameraCalibration& cam, const std::string& host_img, const std::string& target_img,
                       const std::string& depth) {
  ModalityView v;
  v.camera = cam.model;
  v.T_b_c = cam.T_b_c;
  v.bit_depth = cam.bit_depth;
  v.host_raw = io::read_image(host_img);
  v.target_raw = io::read_image(target_img);
  v.host_depth = io::read_exr_depth(depth);
  require(v.host_depth.size() == v.host_raw.size(), "depth map size differs from the image", {depth, 0, ""});
  return v;
}

}  // namespace

SE3 interpolate_groundtruth(const std::vector<GroundTruthState>& gt, int64_t t) {
  require(!gt.empty(), "the sequence has no ground truth (state_groundtruth_estimate0)");
  require(t >= gt.front().t_ns && t <= gt.back().t_ns, "stamp " + std::to_string(t) + " outside the ground truth");
  auto it = std::lower_bound(gt.begin(), gt.end(), t, [](const GroundTruthState& s, int64_t v) { return s.t_ns < v; });
  if (it->t_ns == t || it == gt.begin()) return it->T_w_b;
  const GroundTruthState& a = *std::prev(it);
  const GroundTruthState& b = *it;
  const double s = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return SE3(a.T_w_b.so3().slerp(s, b.T_w_b.so3()),
             (1 - s) * a.T_w_b.translation() + s * b.T_w_b.translation());
}

std::vector<PairInput> load_pairs(const io::Dataset& ds, const LandscapeOptions& opt, Logger& log) {
  const Calibration& calib = ds.calibration();
  const std::string rgb = label_of(calib, Modality::kRgb, "cam0");
  const std::string tir = label_of(calib, Modality::kThermal, "cam2");
  const auto& rgb_frames = ds.frames(rgb);
  const auto& tir_frames = ds.frames(tir);
  const auto rgb_depth = ds.depth_frames(rgb);
  const auto tir_depth = ds.depth_frames(tir);
  require(!rgb_depth.empty() && !tir_depth.empty(),
          "landscape needs ground-truth depth under mav0/depth/cam0 and mav0/depth/cam2", {ds.root(), 0, "depth"});
  const auto frozen_stamps = ds.frozen_stamps(tir);
  const std::set<int64_t> frozen(frozen_stamps.begin(), frozen_stamps.end());
  const auto& gt = ds.groundtruth();
  require(!gt.empty(), "landscape needs mav0/state_groundtruth_estimate0", {ds.root(), 0, ""});
  auto live_tir = [&](int64_t t) {
    const int k = find_stamp(tir_frames, t);
    return (k >= 0 && !frozen.count(tir_frames[k].t_ns)) ? k : -1;
  };
  struct Candidate {
    int rgb_h, rgb_t, tir_h, tir_t, depth_rgb, depth_tir;
  };
  std::vector<Candidate> cands;
  for (int i = 0; i + opt.frame_gap < static_cast<int>(rgb_frames.size()); ++i) {
    const int64_t th = rgb_frames[i].t_ns, tt = rgb_frames[i + opt.frame_gap].t_ns;
    Candidate c{i, i + opt.frame_gap, live_tir(th), live_tir(tt), find_stamp(rgb_depth, th), find_stamp(tir_depth, th)};
    if (c.tir_h < 0 || c.tir_t < 0 || c.depth_rgb < 0 || c.depth_tir < 0) continue;
    if (th < gt.front().t_ns || tt > gt.back().t_ns) continue;
    cands.push_back(c);
  }
  require(!cands.empty(), "no usable host frame (needs cam0+cam2 depth, live TIR frames and ground truth)",
          {ds.root(), 0, ""});
  const int n = std::min<int>(opt.pairs, static_cast<int>(cands.size()));
  std::vector<PairInput> pairs;
  for (int j = 0; j < n; ++j) {
    const Candidate& c = cands[n == 1 ? cands.size() / 2 : static_cast<size_t>(j) * (cands.size() - 1) / (n - 1)];
    PairInput p;
    p.host_t_ns = rgb_frames[c.rgb_h].t_ns;
    p.target_t_ns = rgb_frames[c.rgb_t].t_ns;
    p.T_w_bh = interpolate_groundtruth(gt, p.host_t_ns);
    p.T_w_bt = interpolate_groundtruth(gt, p.target_t_ns);
    p.rgb = make_view(calib.camera(rgb), rgb_frames[c.rgb_h].path, rgb_frames[c.rgb_t].path, rgb_depth[c.depth_rgb].path);
    p.tir = make_view(calib.camera(tir), tir_frames[c.tir_h].path, tir_frames[c.tir_t].path, tir_depth[c.depth_tir].path);
    pairs.push_back(std::move(p));
  }
  log.info("landscape: {} pairs from {} usable hosts", pairs.size(), cands.size());
  return pairs;
}

nlohmann::json write_landscape(const Curves& curves, const std::string& out_dir, const std::string& title,
                               nlohmann::json meta) {
  fs::create_directories(out_dir);
  write_csv((fs::path(out_dir) / "landscape.csv").string(), curves);
  nlohmann::json j = stats_json(curves);
  j["meta"] = std::move(meta);
  config::write_json_file((fs::path(out_dir) / "landscape.json").string(), j);
  io::write_png((fs::path(out_dir) / "landscape.png").string(), render_plot(curves, title), 6);
  return j;
}

nlohmann::json run_landscape(const std::string& sequence_dir, const std::string& out_dir,
                             const LandscapeOptions& opt, Logger& log) {
  const io::Dataset ds = io::Dataset::open(sequence_dir);
  const std::vector<PairInput> pairs = load_pairs(ds, opt, log);
  const Curves curves = sweep(pairs, opt);
  nlohmann::json meta = {{"sequence", sequence_dir}, {"options", config::to_json(opt)}};
  for (const PairInput& p : pairs) meta["pairs"].push_back({{"host_t_ns", p.host_t_ns}, {"target_t_ns", p.target_t_ns}});
  const std::string name = ds.info().value("name", fs::path(sequence_dir).filename().string());
  return write_landscape(curves, out_dir, "residual landscape: " + name, meta);
}

}  // namespace vti::landscape
