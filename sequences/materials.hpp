#pragma once
// Surface appearance in two modalities that share geometry but not paint:
// - RGB: albedo (bricks, windows, road paint, posters, car colours, stains) and emission (lamps),
//   lit by the sun and sky, street lamps or ceiling fixtures (no cast shadows; see the report).
// - Thermal: temperature (sun-heated versus shaded faces, warm engines and windows, hot lamp
//   heads, uniform indoors and at night) and emissivity (glass and metal reflect the cold sky).
#include <vector>

#include "core/geometry/lie.hpp"
#include "sequences/scene.hpp"

namespace vti::sequences {

/// A ray-surface intersection.
struct Hit {
  double t = 0;        ///< ray parameter; with d = R_w_c (x, y, 1) it is the camera Z-depth
  int prim = -2;       ///< primitive index, -1 ground plane, -2 nothing (sky)
  int face = 0;        ///< 0:+x 1:-x 2:+y 3:-y 4:+z(top) 5:-z(bottom) in the primitive's frame
  Vec3 p = Vec3::Zero(), n = Vec3::Zero();  ///< world point and unit normal
  double u = 0, v = 0;  ///< face coordinates [m]
  Vec3 q = Vec3::Zero();  ///< point in the primitive's local frame
};

/// Lighting state for one frame: the lights near the platform and the levels of each environment.
struct LightingContext {
  const Scene* scene = nullptr;
  std::vector<PointLight> lights;  ///< the nearest lights to the camera
  uint64_t seed = 0;
};

/// Picks the lights that matter for a camera at p_w.
LightingContext make_lighting(const Scene& scene, const Vec3& p_w, uint64_t seed);

/// Linear RGB radiance leaving the surface towards the camera; `footprint` = metres per pixel.
Vec3 shade_rgb(const LightingContext& ctx, const Hit& hit, const Vec3& ray_dir_w, double footprint);
/// Angular radius at which the sun's disc is drawn (twice the real one, so that every pixel
/// sample meets it); its radiance is scaled to carry the sun's real irradiance.
constexpr double kSunDiscRadiusDeg = 0.5;
/// Irradiance of the unobstructed sun on a surface facing it, in scene units (radiance * sr).
double sun_lens_irradiance();
double sun_disc_radiance();
/// Linear RGB radiance of the sky (and sun) along a unit direction.
Vec3 sky_rgb(const Scene& scene, const Vec3& dir_w);

struct ThermalSample {
  double temperature_k = 290;
  double emissivity = 0.95;
  double reflected_k = 250;  ///< apparent temperature of what the surface reflects
};
ThermalSample shade_thermal(const LightingContext& ctx, const Hit& hit, double footprint);
/// Apparent sky temperature along a unit direction (the sun is very hot).
double sky_temperature(const Scene& scene, const Vec3& dir_w);

}  // namespace vti::sequences
