#include "eval/map/score.hpp"

#include <algorithm>
#include <cmath>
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
  auto it = std::lower_bound(frames.begin(), frames.end(), t,
                             [](const ImageRecord& r, Timestamp v) { return r.t_ns < v; });
  const ImageRecord* best = nullptr;
  if (it != frames.end()) best = &*it;
  if (it != frames.begin() && (!best || t - (it - 1)->t_ns < best->t_ns - t)) best = &*(it - 1);
  return best;
}
}  // namespace

std::optional<double> ray_distance(const CameraCalibration& cam, const SE3& T_cd_w, const cv::Mat& depth,
                                   const Vec3& p_w, Vec2* uv_out) {
  const Vec3 p_cd = T_cd_w * p_w;
  Vec2 uv;
  if (p_cd.z() < 0.05 || !cam.model.project(p_cd, &uv) || !cam.model.in_image(uv)) return std::nullopt;
  if (uv_out) *uv_out = uv;
  const float z = depth.at<float>(static_cast<int>(std::lround(uv.y())), static_cast<int>(std::lround(uv.x())));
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
  bool calibrated = false;
  for (const auto& c : run.calib.cameras) calibrated = calibrated || c.radiometric.has_value();
  std::vector<double> dist, temp, apparent;
  size_t sky = 0, scene_mismatch = 0, temp_tried = 0;
  for (const auto& [key, ids] : by_image) {
    const auto& [label, t_d] = key;
    const CameraCalibration& cam = run.calib.camera(label);
    const auto& frames = depth_frames[label];
    const auto f = std::find_if(frames.begin(), frames.end(), [&](const ImageRecord& r) { return r.t_ns == t_d; });
    const cv::Mat depth = io::read_exr_depth(f->path);
    const SE3 T_w_bd = gt.T_w_b(t_d);
    const SE3 T_cd_w = (T_w_bd * cam.T_b_c).inverse();
    const double focal = 0.5 * (cam.model.fx + cam.model.fy);
    for (size_t i : ids) {
      const auto& r = run.points[i];
      const Vec3 ray((r.uv.x() - cam.model.cx) / cam.model.fx, (r.uv.y() - cam.model.cy) / cam.model.fy, 1.0);
      const Vec3 p_w = gt.T_w_b(r.t_ns) * (cam.T_b_c * (ray / r.inv_depth));
      const Vec3 p_cd = T_cd_w * p_w;
      Vec2 uv(-1, -1);
      const auto d = ray_distance(cam, T_cd_w, depth, p_w, &uv);
      if (!d) {
        ++(uv.x() < 0 ? uncovered : sky);
        continue;
      }
      const double z = p_cd.z() - *d * p_cd.z() / p_cd.norm();  // the surface's depth on the ray
      PointScore ps;
      ps.distance_m = *d;
      dist.push_back(ps.distance_m);
      if (truth && calibrated && r.modality == Modality::kThermal && cam.radiometric) {
        ++temp_tried;
        const double t_map = cam.radiometric->temperature_k(r.counts & ((1 << cam.bit_depth) - 1));
        const Vec3 d_w = T_cd_w.inverse().rotation() * (p_cd / p_cd.z());
        const auto s = truth->sample(T_cd_w.inverse().translation(), d_w, focal, T_w_bd.translation());
        if (!s || std::abs(s->depth - z) > o.scene_match_m) {
          ++scene_mismatch;
        } else if (std::isfinite(t_map)) {
          ps.has_temperature = true;
          ps.temperature_error_k = t_map - s->temperature_k;
          ps.apparent_error_k = t_map - s->apparent_k;
          temp.push_back(ps.temperature_error_k);
          apparent.push_back(ps.apparent_error_k);
        }
      }
      if (per_point) per_point->push_back(ps);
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
  if (truth && calibrated) {
    j["temperature_k"] = error_summary(temp);
    j["apparent_temperature_k"] = error_summary(apparent);
    j["temperature_scene_mismatch"] = scene_mismatch;
    j["temperature_points_tried"] = temp_tried;
  } else {
    j["temperature_k"] = calibrated ? "no generator scene for this sequence" : "no radiometric calibration";
  }
  return j;
}

}  // namespace vti::map
