#include "eval/map/score.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "core/io/image_io.hpp"

namespace vti::map {

namespace {
double quantile_of(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

const ImageRecord* nearest(const std::vector<ImageRecord>& frames, Timestamp t) {
  auto it = std::lower_bound(frames.begin(), frames.end(), t, [](const ImageRecord& r, Timestamp v) { return r.t_ns < v; });
  const ImageRecord* best = nullptr;
  if (it != frames.end()) best = &*it;
  if (it != frames.begin() && (!best || t - (it - 1)->t_ns < best->t_ns - t)) best = &*(it - 1);
  return best;
}

// Every `stride`-th TIR point: its map temperature against the generator's truth for the raw pixel
// its counts came from, seen from its host's ground-truth pose.
nlohmann::json score_temperatures(const RunData& run, const GroundTruth& gt, const SurfaceTruth& truth,
                                  const ScoreOptions& o) {
  std::vector<size_t> tir;
  for (size_t i = 0; i < run.points.size(); ++i)
    if (run.points[i].modality == Modality::kThermal && gt.covers(run.points[i].t_ns)) tir.push_back(i);
  const size_t stride = std::max<size_t>(1, tir.size() / std::max(1, o.max_temperature_points));
  std::vector<double> kinetic, apparent, centre_apparent;
  size_t sky = 0, out_of_range = 0;
  for (size_t k = 0; k < tir.size(); k += stride) {
    const auto& r = run.points[tir[k]];
    const CameraCalibration& cam = run.calib.camera("cam" + std::to_string(r.camera));
    if (!cam.radiometric) continue;
    const double t_map = cam.radiometric->temperature_k(r.counts & ((1 << cam.bit_depth) - 1));
    if (!std::isfinite(t_map)) {
      ++out_of_range;
      continue;
    }
    const SE3 T_w_b = gt.T_w_b(r.t_ns);
    const Vec2 px(std::round(r.uv_raw.x()), std::round(r.uv_raw.y()));  // the pixel the counts were read at
    SurfaceSample c;
    const double t_pixel = truth.pixel_apparent_k(cam.model, T_w_b * cam.T_b_c, px, T_w_b.translation(), &c);
    if (c.depth == 0) {
      ++sky;
      continue;
    }
    kinetic.push_back(t_map - c.temperature_k);
    centre_apparent.push_back(t_map - c.apparent_k);
    apparent.push_back(t_map - t_pixel);
  }
  return {{"points_scored", kinetic.size()},
          {"stride", stride},
          {"sky", sky},
          {"counts_out_of_range", out_of_range},
          {"optics_blur_px", truth.optics_blur_px()},
          {"vs_surface_temperature_k", error_summary(kinetic)},
          {"vs_apparent_at_pixel_centre_k", error_summary(centre_apparent)},
          {"vs_apparent_through_optics_k", error_summary(apparent)}};
}
}  // namespace

std::optional<double> ray_distance(const CameraCalibration& cam, const SE3& T_cd_w, const cv::Mat& depth,
                                   const Vec3& p_w, Vec2* uv_out, const Vec2& pixel_offset) {
  const Vec3 p_cd = T_cd_w * p_w;
  Vec2 uv;
  if (p_cd.z() < 0.05 || !cam.model.project(p_cd, &uv)) return std::nullopt;
  const Vec2 px(std::round(uv.x()) + pixel_offset.x(), std::round(uv.y()) + pixel_offset.y());
  if (!cam.model.in_image(uv) || !cam.model.in_image(px)) return std::nullopt;
  if (uv_out) *uv_out = uv;
  const float z = depth.at<float>(static_cast<int>(px.y()), static_cast<int>(px.x()));
  if (!(z > 0)) return std::nullopt;
  // The surface point on the ray is p_cd * z / p_cd.z; the distance scales with the ray's length.
  return p_cd.norm() * (p_cd.z() - z) / p_cd.z();
}

nlohmann::json error_summary(const std::vector<double>& e) {
  nlohmann::json j = {{"count", e.size()}};
  if (e.empty()) return j;
  std::vector<double> a;
  for (double x : e) a.push_back(std::abs(x));
  j["median_abs"] = quantile_of(a, 0.5);
  j["p90_abs"] = quantile_of(a, 0.9);
  j["median_signed"] = quantile_of(e, 0.5);
  return j;
}

nlohmann::json score_points(const RunData& run, const io::Dataset& ds, const GroundTruth& gt, const SurfaceTruth* truth,
                            const ScoreOptions& o, std::vector<PointScore>* per_point) {
  // Points grouped by the depth image they are scored in, so that each image is read once.
  std::map<std::pair<std::string, Timestamp>, std::vector<size_t>> by_image;
  std::map<std::string, std::vector<ImageRecord>> depth_frames;
  size_t uncovered = 0;
  for (size_t i = 0; i < run.points.size(); ++i) {
    const auto& r = run.points[i];
    const std::string label = "cam" + std::to_string(r.camera);
    if (!depth_frames.count(label)) depth_frames[label] = ds.depth_frames(label);
    const ImageRecord* f = gt.covers(r.t_ns) ? nearest(depth_frames[label], r.t_ns) : nullptr;
    if (!f || std::llabs(f->t_ns - r.t_ns) > o.max_depth_gap_ns) {
      ++uncovered;
      continue;
    }
    by_image[{label, f->t_ns}].push_back(i);
  }
  std::vector<double> dist, dist_3x3, same_stamp, sigma_z, pixel_check, scene_check;
  std::array<std::vector<double>, 4> by_depth;  // host depth below 5, 5-10, 10-20, from 20 m
  size_t sky = 0;
  for (const auto& [key, ids] : by_image) {
    const auto& [label, t_d] = key;
    const CameraCalibration& cam = run.calib.camera(label);
    const auto& frames = depth_frames[label];
    const auto f = std::find_if(frames.begin(), frames.end(), [&](const ImageRecord& r) { return r.t_ns == t_d; });
    const cv::Mat depth = io::read_exr_depth(f->path);
    const SE3 T_cd_w = (gt.T_w_b(t_d) * cam.T_b_c).inverse();
    for (size_t i : ids) {
      const auto& r = run.points[i];
      const Vec3 ray((r.uv.x() - cam.model.cx) / cam.model.fx, (r.uv.y() - cam.model.cy) / cam.model.fy, 1.0);
      const Vec3 p_w = gt.T_w_b(r.t_ns) * (cam.T_b_c * (ray / r.inv_depth));
      Vec2 uv(-1, -1);
      const auto d = ray_distance(cam, T_cd_w, depth, p_w, &uv);
      if (!d) {
        ++(uv.x() < 0 ? uncovered : sky);
        continue;
      }
      dist.push_back(*d);
      // The exported variance as a depth sigma: sigma_z = sqrt(var) / rho^2.
      sigma_z.push_back(std::isfinite(r.inv_depth_var) ? std::sqrt(r.inv_depth_var) / (r.inv_depth * r.inv_depth)
                                                       : std::numeric_limits<double>::infinity());
      const double host_depth = 1.0 / r.inv_depth;
      by_depth[host_depth < 5 ? 0 : host_depth < 10 ? 1 : host_depth < 20 ? 2 : 3].push_back(*d);
      // Scored in its own host image, a point must land on the pixel it was sampled at, or the
      // conventions (pose, extrinsics, distortion) disagree.
      // The smallest distance over the 3x3 pixels around the projection: lenient at silhouettes,
      // where the nearest pixel may belong to the surface behind.
      double best = *d;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec2 off(dx, dy);
          const auto dn = ray_distance(cam, T_cd_w, depth, p_w, nullptr, off);
          if (dn && std::abs(*dn) < std::abs(best)) best = *dn;
        }
      dist_3x3.push_back(best);
      if (r.t_ns == t_d) {
        same_stamp.push_back(*d);
        pixel_check.push_back((uv - r.uv_raw).norm());
        // The rebuilt scene must give the depth image's depth at the raw pixel the point sits on,
        // or its temperatures are not the sequence's truth.
        const Vec2 px(std::round(r.uv_raw.x()), std::round(r.uv_raw.y()));
        const float z = depth.at<float>(static_cast<int>(px.y()), static_cast<int>(px.x()));
        Vec3 ray_px;
        if (truth && z > 0 && cam.model.unproject(px, &ray_px)) {
          const SE3 T_w_cd = T_cd_w.inverse();
          const SurfaceSample s = truth->sample(T_w_cd.translation(), T_w_cd.rotation() * ray_px,
                                                0.5 * (cam.model.fx + cam.model.fy), gt.T_w_b(t_d).translation());
          scene_check.push_back(s.depth - z);
        }
      }
      if (per_point) per_point->push_back({*d});
    }
  }
  nlohmann::json j = {{"points", run.points.size()},
                      {"not_covered", uncovered},
                      {"sky", sky},
                      {"distance_m", error_summary(dist)}};
  if (!dist.empty()) {
    size_t within = 0;
    for (double d : dist) within += std::abs(d) <= 0.05;
    j["distance_m"]["within_5cm"] = static_cast<double>(within) / dist.size();
  }
  j["distance_m_host_at_a_depth_frame"] = error_summary(same_stamp);
  j["distance_m_best_of_3x3_pixels"] = error_summary(dist_3x3);
  const char* bins[4] = {"below_5m", "5_to_10m", "10_to_20m", "from_20m"};
  for (int b = 0; b < 4; ++b) j["distance_m_by_host_depth"][bins[b]] = error_summary(by_depth[b]);
  // Whether the exported variance ranks the points: the distance per quartile of sigma_z (the
  // variance assumes unit photometric noise, so only its order is meaningful).
  if (dist.size() >= 4) {
    std::vector<size_t> order(dist.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return sigma_z[a] < sigma_z[b]; });
    for (int q = 0; q < 4; ++q) {
      std::vector<double> part;
      for (size_t k = q * order.size() / 4; k < (q + 1) * order.size() / 4; ++k) part.push_back(dist[order[k]]);
      j["distance_m_by_sigma_quartile"].push_back(error_summary(part));
    }
  }
  j["host_pixel_reprojection_px"] = error_summary(pixel_check);
  if (truth) j["scene_rebuild_depth_error_m"] = error_summary(scene_check);
  bool calibrated = false;
  for (const auto& c : run.calib.cameras) calibrated = calibrated || c.radiometric.has_value();
  if (truth && calibrated) j["temperature"] = score_temperatures(run, gt, *truth, o);
  else j["temperature"] = calibrated ? "no generator scene for this sequence" : "no radiometric calibration";
  return j;
}

}  // namespace vti::map
