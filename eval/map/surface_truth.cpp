#include "eval/map/surface_truth.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/radiometry.hpp"
#include "sequences/materials.hpp"
#include "sequences/render.hpp"
#include "sequences/route.hpp"
#include "sequences/scene.hpp"
#include "sequences/spec.hpp"

namespace vti::map {

struct SurfaceTruth::Impl {
  sequences::Scene scene;
  uint64_t seed = 0;
};

SurfaceTruth::SurfaceTruth(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SurfaceTruth::~SurfaceTruth() = default;

std::unique_ptr<SurfaceTruth> SurfaceTruth::open(const nlohmann::json& info) {
  if (!info.contains("name") || !info.contains("profile") || !info.contains("seed")) return nullptr;
  const auto names = sequences::sequence_names();
  const std::string name = info["name"].get<std::string>();
  if (std::find(names.begin(), names.end(), name) == names.end()) return nullptr;
  const auto spec = sequences::scaled_spec(sequences::sequence_spec(name),
                                           sequences::profile_by_name(info["profile"].get<std::string>(), name));
  auto impl = std::make_unique<Impl>();
  impl->seed = info["seed"].get<uint64_t>();
  impl->scene = sequences::build_scene(spec, sequences::Route::build(spec), impl->seed);
  return std::unique_ptr<SurfaceTruth>(new SurfaceTruth(std::move(impl)));
}

std::optional<SurfaceSample> SurfaceTruth::sample(const Vec3& o_w, const Vec3& d_w, double focal,
                                                  const Vec3& platform_w) const {
  sequences::Hit hit;
  hit.t = 1e30;
  if (!sequences::CameraRenderer::trace_brute(impl_->scene, o_w, d_w, &hit) || hit.prim == -2) return std::nullopt;
  const auto lighting = sequences::make_lighting(impl_->scene, platform_w, impl_->seed);
  // The renderer's texture footprint (render.cpp): widened at grazing angles.
  const double cosi = std::max(0.15, std::abs(hit.n.dot(d_w.normalized())));
  const sequences::ThermalSample ts = sequences::shade_thermal(lighting, hit, hit.t / focal / cosi);
  const sequences::Radiometry rad;
  const double signal = ts.emissivity * rad.signal(ts.temperature_k) + (1 - ts.emissivity) * rad.signal(ts.reflected_k);
  SurfaceSample s;
  s.depth = hit.t;
  s.temperature_k = ts.temperature_k;
  s.apparent_k = rad.planck().temperature_k(signal + rad.O);
  return s;
}

}  // namespace vti::map
