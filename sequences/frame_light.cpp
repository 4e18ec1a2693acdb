#include "sequences/frame_light.hpp"

#include <algorithm>
#include <cmath>

#include "sequences/materials.hpp"
#include "sequences/render.hpp"

namespace vti::sequences {

double sun_visibility(const Scene& scene, const Vec3& o_w) {
  if (scene.night || scene.sun_dir_w.z() <= 0) return 0.0;
  const Vec3 s = scene.sun_dir_w, a = s.unitOrthogonal(), b = s.cross(a);
  const double r = 0.7 * kSunDiscRadiusDeg * M_PI / 180.0;
  int visible = 0;
  for (int i = 0; i < 5; ++i) {
    const double phi = 0.5 * M_PI * i;
    const Vec3 d = i == 0 ? s : Vec3(s + r * (std::cos(phi) * a + std::sin(phi) * b)).normalized();
    Hit hit;
    visible += !CameraRenderer::trace_brute(scene, o_w, d, &hit);
  }
  return visible / 5.0;
}

double flicker_scale(double t, double exposure_s, double mains_hz, double phase, double depth) {
  const double w = 4.0 * M_PI * mains_hz;
  const double e = std::max(1e-7, exposure_s);
  return 1.0 + depth * (std::sin(w * (t + 0.5 * e) + phase) - std::sin(w * (t - 0.5 * e) + phase)) / (w * e);
}

}  // namespace vti::sequences
