#include "eval/map/map.hpp"

#include <filesystem>
#include <fstream>

#include "core/common/error.hpp"
#include "core/io/dataset.hpp"
#include "core/io/image_io.hpp"
#include "eval/map/cloud.hpp"
#include "eval/map/render.hpp"
#include "eval/map/score.hpp"

namespace fs = std::filesystem;

namespace vti::map {

namespace {

// Every point with a colour: RGB-hosted ones, and TIR ones coloured from the RGB camera.
std::vector<ColouredPoint> rgb_points(const RunData& run, double max_depth_m) {
  std::vector<ColouredPoint> out;
  for (size_t i = 0; i < run.points.size(); ++i)
    if (const auto& r = run.points[i]; run.coloured[i] && r.inv_depth * max_depth_m >= 1.0) {
      ColouredPoint p;
      p.p = r.p_w;
      p.rgb = r.rgb;
      p.has_rgb = true;
      out.push_back(p);
    }
  return out;
}

struct Prepared {
  RunData run;
  std::vector<ColouredPoint> thermal, thermal_filtered;
  bool calibrated = false;
  size_t too_far = 0, rgb_coloured = 0;
  FilterCounts counts;
  std::optional<io::Dataset> ds;
  std::optional<GroundTruth> gt;
  RenderInput render;
};

Prepared prepare(const std::string& run_dir, const std::string& sequence_dir, const MapOptions& o) {
  Prepared p;
  p.run = load_run(run_dir);
  if (!sequence_dir.empty()) {
    p.ds.emplace(io::Dataset::open(sequence_dir));
    p.rgb_coloured = colour_from_rgb_camera(*p.ds, "cam0", &p.run);
  }
  p.thermal = thermal_points(p.run, o.max_depth_m, &p.calibrated, &p.too_far);
  const std::string ply = (fs::path(run_dir) / "points.ply").string();
  require(p.too_far == 0 || !p.thermal.empty(),
          "all " + std::to_string(p.too_far) + " TIR points lie beyond max_depth_m", {ply, 0, "max_depth_m"});
  require(!p.thermal.empty(), "the run has no TIR points (its host camera is not thermal): no temperature map", {ply});
  p.thermal_filtered = filter_cloud(p.thermal, o, &p.counts);
  for (const auto& s : p.run.trajectory) p.render.trajectory.push_back(s.T_w_b.translation());
  if (p.ds) {
    p.gt.emplace(p.ds->groundtruth());
    // Ground truth drawn in the estimate's world, so that the map stays as estimated.
    const SE3 T_gt_est = align_estimate_to_truth(p.run.trajectory, *p.gt);
    const SE3 T_est_gt = T_gt_est.inverse();
    for (const auto& s : p.gt->states()) p.render.truth.push_back(T_est_gt * s.T_w_b.translation());
  }
  p.render.points = p.thermal_filtered;
  p.render.calibrated = p.calibrated;
  return p;
}

std::string title_of(const Prepared& p, const std::string& run_dir) {
  std::string seq = p.ds ? p.ds->info().value("name", std::string()) : std::string();
  if (seq.empty()) seq = fs::path(run_dir).lexically_normal().filename().string();
  return seq + ": TIR map, " + std::to_string(p.thermal_filtered.size()) + " points" +
         (p.calibrated ? " (apparent temperature)" : " (raw counts: no radiometric calibration)");
}

}  // namespace

nlohmann::json build_map(const MapRequest& q) {
  require(!q.out_dir.empty(), "an output folder is required", {"", 0, "--out"});
  Prepared p = prepare(q.run_dir, q.sequence_dir, q.options);
  fs::create_directories(q.out_dir);
  const fs::path out(q.out_dir);
  p.render.title = title_of(p, q.run_dir);
  write_cloud(p.thermal_filtered, (out / "map_tir").string());
  nlohmann::json j = {{"run", q.run_dir},
                      {"points_exported", p.run.points.size()},
                      {"tir_points", p.counts.input},
                      {"tir_beyond_max_depth", p.too_far},
                      {"tir_after_voxel", p.counts.after_voxel},
                      {"tir_after_outlier_removal", p.counts.after_outliers},
                      {"voxel_m", q.options.voxel_m},
                      {"value", p.calibrated ? "apparent temperature [K]" : "raw counts (no radiometric calibration)"}};
  const auto rgb = rgb_points(p.run, q.options.max_depth_m);
  if (!rgb.empty()) {
    FilterCounts n;
    const auto rgb_filtered = filter_cloud(rgb, q.options, &n);
    write_cloud(rgb_filtered, (out / "map_rgb").string());
    RenderInput colour = p.render;
    colour.points = rgb_filtered;
    colour.by_rgb = true;
    colour.title = "RGB map, " + std::to_string(rgb_filtered.size()) + " points (colour from " +
                   (p.rgb_coloured > 0 ? "cam0 at the TIR host's stamp)" : "the RGB host)");
    io::write_png((out / "map_rgb.png").string(), render_views(colour, q.options.image_width));
    j["rgb_points"] = n.input;
    j["tir_points_coloured_from_cam0"] = p.rgb_coloured;
    j["rgb_after_outlier_removal"] = n.after_outliers;
  } else {
    j["rgb_points"] = 0;
  }
  io::write_png((out / "map.png").string(), render_views(p.render, q.options.image_width));
  if (p.ds) {
    const auto truth = SurfaceTruth::open(p.ds->info());
    j["score"] = score_points(p.run, *p.ds, *p.gt, truth.get());
  }
  std::ofstream((out / "map.json").string()) << j.dump(2) << "\n";
  return j;
}

void render_map_png(const std::string& run_dir, const std::string& sequence_dir, const std::string& png_path,
                    const MapOptions& o) {
  Prepared p = prepare(run_dir, sequence_dir, o);
  p.render.title = title_of(p, run_dir);
  io::write_png(png_path, render_views(p.render, o.image_width));
}

}  // namespace vti::map
