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

namespace {

// The figures gathered over the points, one list per summary.
struct DistanceTally {
  std::vector<double> dist, dist_3x3, same_stamp, sigma_z, pixel_check, scene_check;
  std::array<std::vector<double>, 4> by_depth;  // host depth below 5, 5-10, 10-20, from 20 m
  size_t uncovered = 0, sky = 0;

  void add(const io::MapPointRecord& r, double d, double d_3x3) {
    dist.push_back(d);
    dist_3x3.push_back(d_3x3);
    // The exported variance as a depth sigma: sigma_z = sqrt(var) / rho^2.
    sigma_z.push_back(std::isfinite(r.inv_depth_var) ? std::sqrt(r.inv_depth_var) / (r.inv_depth * r.inv_depth)
                                                     : std::numeric_limits<double>::infinity());
    const double z = 1.0 / r.inv_depth;
    by_depth[z < 5 ? 0 : z < 10 ? 1 : z < 20 ? 2 : 3].push_back(d);
  }
  nlohmann::json to_json() const;
};

nlohmann::json DistanceTally::to_json() const {
  nlohmann::json j = {{"not_covered", uncovered}, {"sky", sky}, {"distance_m", error_summary(dist)}};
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
    for (size_t q = 0; q < 4; ++q) {
      std::vector<double> part;
      for (size_t k = q * order.size() / 4; k < (q + 1) * order.size() / 4; ++k) part.push_back(dist[order[k]]);
      j["distance_m_by_sigma_quartile"].push_back(error_summary(part));
    }
  }
  j["host_pixel_reprojection_px"] = error_summary(pixel_check);
  if (!scene_check.empty()) j["scene_rebuild_depth_error_m"] = error_summary(scene_check);
  return j;
}

// The smallest distance over the 3x3 pixels around the projection: lenient at silhouettes, where
// the nearest pixel may belong to the surface behind.
double best_of_3x3(const CameraCalibration& cam, const SE3& T_cd_w, const cv::Mat& depth, const Vec3& p_w, double d) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const auto dn = ray_distance(cam, T_cd_w, depth, p_w, nullptr, Vec2(dx, dy));
      if (dn && std::abs(*dn) < std::abs(d)) d = *dn;
    }
  return d;
}

// The rebuilt scene's depth at a raw pixel against the depth image's: its temperatures are the
// sequence's truth only if they agree.
std::optional<double> scene_depth_error(const SurfaceTruth& truth, const CameraCalibration& cam, const SE3& T_w_cd,
                                        const Vec3& platform_w, const cv::Mat& depth, const Vec2& raw_uv) {
  const Vec2 px(std::round(raw_uv.x()), std::round(raw_uv.y()));
  const float z = depth.at<float>(static_cast<int>(px.y()), static_cast<int>(px.x()));
  Vec3 ray;
  if (!(z > 0) || !cam.model.unproject(px, &ray)) return std::nullopt;
  const SurfaceSample s =
      truth.sample(T_w_cd.translation(), T_w_cd.rotation() * ray, 0.5 * (cam.model.fx + cam.model.fy), platform_w);
  return s.depth - z;
}

// Scores the points `ids` of camera `label` in its depth image at t_d.
void score_in_depth_image(const RunData& run, const GroundTruth& gt, const SurfaceTruth* truth, const std::string& label,
                          const ImageRecord& frame, const std::vector<size_t>& ids, DistanceTally* tally) {
  const CameraCalibration& cam = run.calib.camera(label);
  const cv::Mat depth = io::read_exr_depth(frame.path);
  const SE3 T_w_cd = gt.T_w_b(frame.t_ns) * cam.T_b_c;
  const SE3 T_cd_w = T_w_cd.inverse();
  for (size_t i : ids) {
    const auto& r = run.points[i];
    const Vec3 ray((r.uv.x() - cam.model.cx) / cam.model.fx, (r.uv.y() - cam.model.cy) / cam.model.fy, 1.0);
    const Vec3 p_w = gt.T_w_b(r.t_ns) * (cam.T_b_c * (ray / r.inv_depth));
    Vec2 uv(-1, -1);
    const auto d = ray_distance(cam, T_cd_w, depth, p_w, &uv);
    if (!d) {
      ++(uv.x() < 0 ? tally->uncovered : tally->sky);
      continue;
    }
    tally->add(r, *d, best_of_3x3(cam, T_cd_w, depth, p_w, *d));
    if (r.t_ns != frame.t_ns) continue;
    tally->same_stamp.push_back(*d);
    // Scored in its own host image, a point must land on the pixel it was sampled at, or the
    // conventions (pose, extrinsics, distortion) disagree.
    tally->pixel_check.push_back((uv - r.uv_raw).norm());
    if (!truth) continue;
    if (const auto e = scene_depth_error(*truth, cam, T_w_cd, gt.T_w_b(frame.t_ns).translation(), depth, r.uv_raw))
      tally->scene_check.push_back(*e);
  }
}

}  // namespace

nlohmann::json score_points(const RunData& run, const io::Dataset& ds, const GroundTruth& gt, const SurfaceTruth* truth,
                            const ScoreOptions& o) {
  // Points grouped by the depth image they are scored in, so that each image is read once.
  std::map<std::pair<std::string, Timestamp>, std::pair<ImageRecord, std::vector<size_t>>> by_image;
  std::map<std::string, std::vector<ImageRecord>> depth_frames;
  DistanceTally tally;
  for (size_t i = 0; i < run.points.size(); ++i) {
    const auto& r = run.points[i];
    const std::string label = "cam" + std::to_string(r.camera);
    if (!depth_frames.count(label)) depth_frames[label] = ds.depth_frames(label);
    const ImageRecord* f = gt.covers(r.t_ns) ? nearest(depth_frames[label], r.t_ns) : nullptr;
    if (!f || std::llabs(f->t_ns - r.t_ns) > o.max_depth_gap_ns) {
      ++tally.uncovered;
      continue;
    }
    auto& slot = by_image[{label, f->t_ns}];
    slot.first = *f;
    slot.second.push_back(i);
  }
  for (const auto& [key, image] : by_image)
    score_in_depth_image(run, gt, truth, key.first, image.first, image.second, &tally);
  nlohmann::json j = tally.to_json();
  j["points"] = run.points.size();
  bool calibrated = false;
  for (const auto& c : run.calib.cameras) calibrated = calibrated || c.radiometric.has_value();
  if (truth && calibrated) j["temperature"] = score_temperatures(run, gt, *truth, o);
  else j["temperature"] = calibrated ? "no generator scene for this sequence" : "no radiometric calibration";
  return j;
}

}  // namespace vti::map
