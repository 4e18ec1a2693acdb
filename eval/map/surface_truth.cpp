#include "eval/map/surface_truth.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/radiometry.hpp"
#include "sequences/materials.hpp"
#include "sequences/render.hpp"
#include "sequences/route.hpp"
#include "sequences/scene.hpp"
#include "sequences/spec.hpp"
#include "sequences/tir_sensor.hpp"

namespace vti::map {

struct SurfaceTruth::Impl {
  sequences::Scene scene;
  uint64_t seed = 0;
  double blur_px = 1.0;
};

SurfaceTruth::SurfaceTruth(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SurfaceTruth::~SurfaceTruth() = default;

std::unique_ptr<SurfaceTruth> SurfaceTruth::open(const nlohmann::json& info) {
  if (!info.contains("name") || !info.contains("profile") || !info.contains("seed")) return nullptr;
  const auto names = sequences::sequence_names();
  const std::string name = info["name"].get<std::string>();
  if (std::find(names.begin(), names.end(), name) == names.end()) return nullptr;
  const auto profile = sequences::profile_by_name(info["profile"].get<std::string>(), name);
  const auto spec = sequences::scaled_spec(sequences::sequence_spec(name), profile);
  auto impl = std::make_unique<Impl>();
  // As TirSensor: the blur is given at 640x512 and scales with the image (both variants share it).
  impl->blur_px = std::max(0.3, sequences::TirSensorOptions{}.blur_sigma_px * profile.image_scale);
  impl->seed = info["seed"].get<uint64_t>();
  impl->scene = sequences::build_scene(spec, sequences::Route::build(spec), impl->seed);
  return std::unique_ptr<SurfaceTruth>(new SurfaceTruth(std::move(impl)));
}

double SurfaceTruth::optics_blur_px() const { return impl_->blur_px; }

double SurfaceTruth::pixel_apparent_k(const CameraModel& cam, const SE3& T_w_c, const Vec2& px, const Vec3& platform_w,
                                      SurfaceSample* centre) const {
  const double sigma = impl_->blur_px;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  const double focal = 0.5 * (cam.fx + cam.fy);
  const Mat3 R = T_w_c.rotation();
  double sum = 0, wsum = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      Vec3 ray;
      if (!cam.unproject(px + Vec2(dx, dy), &ray)) continue;
      const SurfaceSample s = sample(T_w_c.translation(), R * ray, focal, platform_w);
      if (dx == 0 && dy == 0 && centre) *centre = s;
      const double w = std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
      sum += w * s.signal;
      wsum += w;
    }
  const sequences::Radiometry rad;
  return rad.planck().temperature_k(sum / wsum + rad.O);
}

SurfaceSample SurfaceTruth::sample(const Vec3& o_w, const Vec3& d_w, double focal, const Vec3& platform_w) const {
  const sequences::Radiometry rad;
  sequences::Hit hit;
  SurfaceSample s;
  if (!sequences::CameraRenderer::trace_brute(impl_->scene, o_w, d_w, &hit)) {
    s.temperature_k = sequences::sky_temperature(impl_->scene, d_w.normalized());
    s.signal = rad.signal(s.temperature_k);
    s.apparent_k = s.temperature_k;
    return s;
  }
  const auto lighting = sequences::make_lighting(impl_->scene, platform_w, impl_->seed);
  // The renderer's texture footprint (render.cpp): widened at grazing angles.
  const double cosi = std::max(0.15, std::abs(hit.n.dot(d_w.normalized())));
  const sequences::ThermalSample ts = sequences::shade_thermal(lighting, hit, hit.t / focal / cosi);
  s.depth = hit.t;
  s.temperature_k = ts.temperature_k;
  s.signal = ts.emissivity * rad.signal(ts.temperature_k) + (1 - ts.emissivity) * rad.signal(ts.reflected_k);
  s.apparent_k = rad.planck().temperature_k(s.signal + rad.O);
  return s;
}

}  // namespace vti::map
