#include "sequences/materials.hpp"

#include <algorithm>
#include <cmath>

#include "sequences/noise.hpp"

namespace vti::sequences {

namespace {

// Scene light levels (scene radiance units: a white surface facing the sun at noon is about 1).
constexpr double kSunIrradiance = 1.0, kSkyIrradiance = 0.25;
constexpr double kNightAmbient = 1.0e-4, kDarkIndoorAmbient = 5.0e-5, kLitIndoorAmbient = 0.006;
constexpr double kAirDay = 288.0, kAirNight = 281.0, kIndoor = 293.0;

Vec3 v3(double a, double b, double c) { return Vec3(a, b, c); }

// Window grid on a facade face: returns 1 inside a pane, 0 on the wall, and frame width in between.
struct WindowCell {
  double pane;  // filtered coverage of glass
  double frame; // filtered coverage of the frame ring
  uint64_t key; // which window (for lit-at-night choice)
};
WindowCell windows(double u, double v, double fp, uint64_t seed) {
  const double col = 2.2, floor_h = 3.0;
  const double pu = filtered_pulse(u - 0.55, col, 1.1 / col, fp);
  const double pv = filtered_pulse(v - 0.9, floor_h, 1.4 / floor_h, fp);
  const double fu = filtered_pulse(u - 0.47, col, 1.26 / col, fp);
  const double fv = filtered_pulse(v - 0.82, floor_h, 1.56 / floor_h, fp);
  WindowCell w;
  w.pane = pu * pv;
  w.frame = std::max(0.0, fu * fv - w.pane);
  w.key = hash3(seed, static_cast<uint64_t>(std::floor(u / col)), static_cast<uint64_t>(std::floor(v / floor_h)));
  return w;
}

// Running-bond bricks with mortar; blends to the mean colour when bricks are below a pixel.
Vec3 bricks(double u, double v, double fp, uint64_t seed) {
  const double bh = 0.075, bw = 0.24;
  const double row = std::floor(v / bh);
  const double uu = u + (static_cast<int64_t>(row) % 2 == 0 ? 0.0 : 0.5 * bw);
  const double brick = filtered_pulse(uu, bw, 0.95, fp) * filtered_pulse(v, bh, 0.84, fp);
  const Vec3 mean = v3(0.42, 0.21, 0.15);
  const double h = hash_to_unit(hash3(seed, static_cast<uint64_t>(std::floor(uu / bw)), static_cast<uint64_t>(row)));
  const double detail = std::clamp(1.0 - (fp - 0.03) / 0.06, 0.0, 1.0);  // fade per-brick colour with distance
  const Vec3 c = mean * (1.0 + detail * (h - 0.5) * 0.5);
  const Vec3 mortar = v3(0.55, 0.53, 0.5);
  return brick * c + (1 - brick) * mortar;
}

Vec3 car_colour(double param) {
  static const Vec3 palette[] = {v3(0.5, 0.05, 0.04), v3(0.05, 0.12, 0.4), v3(0.7, 0.7, 0.68), v3(0.04, 0.04, 0.045),
                                 v3(0.4, 0.42, 0.44), v3(0.1, 0.3, 0.12)};
  return palette[static_cast<int>(param * 6) % 6];
}

struct Surface {
  Vec3 albedo = Vec3::Constant(0.3);
  Vec3 emission = Vec3::Zero();
};

Surface surface_rgb(const Scene& scene, const Primitive* pr, const Hit& h, double fp, uint64_t seed) {
  Surface s;
  const bool vertical = h.face < 4;
  const double lt = pr && pr->low_texture ? 0.08 : 1.0;  // low-texture surfaces keep a whisper of noise
  const uint64_t ps = pr ? hash_combine(seed, pr->id) : seed;
  const Material m = pr ? pr->material : Material::kGround;
  switch (m) {
    case Material::kGround: {
      const double n = fbm(seed + 11, h.p.x(), h.p.y(), 3.0, 8, fp);
      const double patch = fbm(seed + 12, h.p.x(), h.p.y(), 9.0, 2, fp);
      s.albedo = (patch > 0 ? v3(0.12, 0.2, 0.07) : v3(0.2, 0.17, 0.12)) * (1.0 + 0.45 * n);
      break;
    }
    case Material::kAsphalt: {
      const double n = fbm(seed + 21, h.p.x(), h.p.y(), 1.2, 7, fp);
      const double patch = fbm(seed + 22, h.p.x(), h.p.y(), 6.0, 2, fp);
      s.albedo = Vec3::Constant(0.1 * (1.0 + 0.35 * n + 0.2 * patch));
      break;
    }
    case Material::kMarking:
      s.albedo = Vec3::Constant(0.72 * (1.0 + 0.1 * fbm(seed + 31, h.p.x(), h.p.y(), 0.5, 4, fp)));
      break;
    case Material::kPavement: {
      if (!vertical) {
        const double tile = filtered_pulse(h.p.x(), 0.4, 0.95, fp) * filtered_pulse(h.p.y(), 0.4, 0.95, fp);
        const double th = hash_to_unit(hash3(ps, static_cast<uint64_t>(std::floor(h.p.x() / 0.4)),
                                             static_cast<uint64_t>(std::floor(h.p.y() / 0.4))));
        const double detail = std::clamp(1.0 - (fp - 0.05) / 0.1, 0.0, 1.0);
        s.albedo = Vec3::Constant((0.3 + detail * 0.08 * (th - 0.5)) * (0.75 + 0.25 * tile) *
                                  (1.0 + 0.15 * fbm(seed + 41, h.p.x(), h.p.y(), 1.0, 5, fp)));
      } else {
        s.albedo = Vec3::Constant(0.38 * (1.0 + 0.1 * fbm(seed + 42, h.u, h.v, 0.5, 4, fp)));
      }
      break;
    }
    case Material::kBrickFacade:
    case Material::kPlasterFacade: {
      if (!vertical) {
        s.albedo = Vec3::Constant(0.15);
        break;
      }
      Vec3 wall;
      if (m == Material::kBrickFacade) {
        wall = bricks(h.u, h.v, fp, ps);
      } else {
        static const Vec3 plaster[] = {v3(0.7, 0.65, 0.55), v3(0.6, 0.6, 0.62), v3(0.55, 0.62, 0.7),
                                       v3(0.75, 0.72, 0.68)};
        wall = plaster[static_cast<int>(pr->param * 4) % 4] * (1.0 + 0.12 * fbm(ps, h.u, h.v, 4.0, 7, fp));
        // A painted shop band at the ground floor: paint only, absent in the thermal image.
        const double band = filtered_pulse(h.v - 2.7, 100.0, 0.35 / 100.0, fp);
        wall = (1 - band) * wall + band * car_colour(pr->param * 3.7 - std::floor(pr->param * 3.7));
      }
      const WindowCell w = windows(h.u, h.v, fp, ps);
      const Vec3 glass = v3(0.05, 0.06, 0.08);
      s.albedo = w.pane * glass + w.frame * Vec3::Constant(0.65) + (1 - w.pane - w.frame) * wall;
      if (scene.night && hash_to_unit(w.key) < 0.3) s.emission = w.pane * v3(0.0012, 0.0009, 0.0005);
      break;
    }
    case Material::kCar: {
      const Vec3 body = car_colour(pr->param);
      const bool cabin = pr->half.z() < 0.3;  // the upper box of a car
      if (cabin && vertical) {
        const double glass = filtered_pulse(h.v - 0.08, 100.0, 0.36 / 100.0, fp);
        s.albedo = glass * v3(0.04, 0.05, 0.06) + (1 - glass) * body;
      } else if (vertical) {
        const double tyre = 1.0 - filtered_pulse(h.v - 0.22, 100.0, 10.0 / 100.0, fp);
        s.albedo = tyre * Vec3::Constant(0.03) + (1 - tyre) * body;
        if (h.face == 0 || h.face == 1) {  // head/tail lights
          const double lamp = filtered_pulse(h.u - 0.15, pr->half.y() * 2 - 0.3, 0.2, fp) *
                              filtered_pulse(h.v - 0.5, 100.0, 0.12 / 100.0, fp);
          s.albedo = (1 - lamp) * s.albedo + lamp * (h.face == 0 ? v3(0.85, 0.85, 0.8) : v3(0.6, 0.05, 0.03));
        }
      } else {
        s.albedo = body;
      }
      break;
    }
    case Material::kMetalPole: s.albedo = Vec3::Constant(0.35); break;
    case Material::kLampHead:
      s.albedo = Vec3::Constant(0.25);
      if (scene.night && h.face == 5) s.emission = v3(2.0, 1.7, 1.2).cwiseProduct(scene.street_lamp_tint);
      break;
    case Material::kTrunk:
      s.albedo = v3(0.22, 0.15, 0.09) * (1.0 + 0.4 * fbm(ps, h.u * 3, h.v, 0.6, 5, fp));
      break;
    case Material::kFoliage: {
      const double n = fbm(ps, h.u + h.p.z(), h.v + h.p.x(), 0.8, 7, fp);
      s.albedo = v3(0.09, 0.2, 0.06) * std::max(0.1, 1.0 + 0.9 * n);
      break;
    }
    case Material::kConcreteFloor: {
      const double n = fbm(seed + 51, h.p.x(), h.p.y(), 2.0, 8, fp);
      const double stain = fbm(seed + 52, h.p.x(), h.p.y(), 5.0, 3, fp);
      s.albedo = Vec3::Constant(0.33 * (1.0 + lt * (0.25 * n + 0.2 * stain)));
      break;
    }
    case Material::kParkingLine: s.albedo = v3(0.75, 0.65, 0.2); break;
    case Material::kWall:
    case Material::kPlainWall: {
      const double n = fbm(ps, h.u, h.v, 3.0, 7, fp);
      Vec3 wall = Vec3::Constant(0.55 * (1.0 + lt * 0.15 * n));
      if (m == Material::kWall && vertical) {
        // Painted band and posters: paint detail for RGB only.
        const double band = filtered_pulse(h.v - 1.0, 100.0, 0.3 / 100.0, fp);
        wall = (1 - band) * wall + band * v3(0.1, 0.25, 0.5);
        const double cell = 5.0;
        const uint64_t k = hash3(ps, 77, static_cast<uint64_t>(std::floor(h.u / cell)));
        if (hash_to_unit(k) < 0.45) {
          const double poster = filtered_pulse(h.u - 1.5, cell, 1.2 / cell, fp) *
                                filtered_pulse(h.v - 1.4, 100.0, 0.9 / 100.0, fp);
          const Vec3 pc = car_colour(hash_to_unit(mix64(k))) * (1.0 + 0.5 * fbm(k, h.u, h.v, 0.3, 4, fp));
          wall = (1 - poster) * wall + poster * pc;
        }
      }
      s.albedo = wall;
      break;
    }
    case Material::kPillar: {
      Vec3 c = Vec3::Constant(0.5 * (1.0 + lt * 0.2 * fbm(ps, h.u, h.v, 1.0, 6, fp)));
      if (!pr->low_texture && vertical && h.v < 1.0) {  // hazard stripes
        const double stripe = filtered_pulse(h.u + h.v, 0.3, 0.5, fp);
        c = stripe * v3(0.7, 0.6, 0.05) + (1 - stripe) * Vec3::Constant(0.05);
      }
      s.albedo = c;
      break;
    }
    case Material::kCeiling:
      s.albedo = Vec3::Constant(0.45 * (1.0 + lt * 0.15 * fbm(seed + 61, h.p.x(), h.p.y(), 2.0, 6, fp)));
      break;
    case Material::kCeilingLight:
      s.albedo = Vec3::Constant(0.6);
      if (h.face == 5)
        s.emission = (pr->dark ? v3(1.2, 1.25, 1.3) : v3(4.0, 4.1, 4.3)).cwiseProduct(scene.indoor_lamp_tint);
      break;
    case Material::kLightPanel:
      s.albedo = Vec3::Constant(0.8);
      s.emission = v3(1.6, 1.7, 1.9);
      break;
  }
  return s;
}

// Fine-scale thermal structure that the RGB print does not carry: aggregate, porosity, moisture,
// dirt and wear change a surface's temperature and emissivity at centimetre to decimetre scale.
// A rough spectrum (amplitude 0.75 per octave instead of fbm's usual 0.5) keeps that structure
// down to the pixel footprint, where the prefilter fades each octave out. Its own seeds: it shares
// nothing with the albedo noise.
double rough(uint64_t seed, double x, double y, double base_wavelength, int octaves, double fp) {
  return fbm(seed, x, y, base_wavelength, octaves, fp, 0.75);
}

// Floor slabs conduct heat out of (or, by day, into) a building: a band along each floor line of
// a facade that is warmer than the wall at night and slightly warmer by day. Geometry of the
// building, absent in the RGB texture (which has windows but no slab lines).
double slab_band(double v, double fp) { return filtered_pulse(v - 2.85, 3.0, 0.35 / 3.0, fp); }

}  // namespace

LightingContext make_lighting(const Scene& scene, const Vec3& p_w, uint64_t seed) {
  LightingContext ctx;
  ctx.scene = &scene;
  ctx.seed = seed;
  std::vector<std::pair<double, int>> near;
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const double d = (scene.lights[i].p_w - p_w).norm();
    if (d < 45.0) near.emplace_back(d, static_cast<int>(i));
  }
  std::sort(near.begin(), near.end());
  for (size_t i = 0; i < near.size() && i < 10; ++i) ctx.lights.push_back(scene.lights[near[i].second]);
  return ctx;
}

// The disc carries the sun's irradiance: the shading's unit (a white surface facing the sun has
// radiance kSunIrradiance) means an irradiance of pi * kSunIrradiance at normal incidence.
double sun_lens_irradiance() { return M_PI * kSunIrradiance; }
double sun_disc_radiance() {
  const double omega = 2.0 * M_PI * (1.0 - std::cos(kSunDiscRadiusDeg * M_PI / 180.0));
  return sun_lens_irradiance() / omega;
}

Vec3 sky_rgb(const Scene& scene, const Vec3& d) {
  const double el = std::asin(std::clamp(d.z(), -1.0, 1.0));
  if (scene.night) {
    const double glow = std::exp(-std::max(0.0, el) / 0.15);
    return v3(6e-5, 6e-5, 1.2e-4) + glow * v3(2.5e-4, 1.8e-4, 1.0e-4);
  }
  const double h = std::clamp(el / (0.5 * M_PI), 0.0, 1.0);
  const double horizon = std::pow(1.0 - h, 3.0);
  Vec3 c = (1 - horizon) * v3(0.15, 0.27, 0.58) + horizon * v3(0.5, 0.55, 0.62);
  const double gamma = std::acos(std::clamp(d.dot(scene.sun_dir_w), -1.0, 1.0));
  // Sun disc (drawn at 0.5 deg radius so one sample per pixel always meets it) and aureole.
  if (gamma < kSunDiscRadiusDeg * M_PI / 180.0) return Vec3::Constant(sun_disc_radiance());
  c += v3(1.0, 0.95, 0.85) * (4.0 * std::exp(-gamma / 0.04) + 0.8 * std::exp(-gamma / 0.2));
  return c;
}

double sky_temperature(const Scene& scene, const Vec3& d) {
  if (!scene.night && d.dot(scene.sun_dir_w) > std::cos(0.5 * M_PI / 180.0)) return 1500.0;
  const double s = std::clamp(d.z(), 0.0, 1.0);
  const double base = scene.night ? 215.0 : 228.0;
  return base + (scene.night ? 60.0 : 55.0) * std::pow(1.0 - s, 6.0);
}

Vec3 shade_rgb(const LightingContext& ctx, const Hit& h, const Vec3& ray_dir_w, double fp) {
  const Scene& scene = *ctx.scene;
  const Primitive* pr = h.prim >= 0 ? &scene.primitives[h.prim] : nullptr;
  const Surface s = surface_rgb(scene, pr, h, fp, ctx.seed);
  const bool indoor = pr && pr->indoor;
  const bool dark = pr ? pr->dark : false;
  Vec3 E = Vec3::Zero();
  if (!indoor) {
    if (!scene.night) {
      E += Vec3::Constant(kSunIrradiance * std::max(0.0, h.n.dot(scene.sun_dir_w))).cwiseProduct(v3(1.0, 0.97, 0.9));
      E += Vec3::Constant(kSkyIrradiance * (0.55 + 0.45 * h.n.z())).cwiseProduct(v3(0.8, 0.9, 1.1));
    } else {
      E += Vec3::Constant(kNightAmbient * (0.6 + 0.4 * h.n.z()));
    }
  } else {
    E += Vec3::Constant(dark ? kDarkIndoorAmbient : kLitIndoorAmbient);
  }
  for (const auto& l : ctx.lights) {
    if (l.indoor != indoor) continue;  // walls stand between indoor fixtures and the street
    Vec3 dl = l.p_w - h.p;
    const double d2 = std::max(0.05, dl.squaredNorm());
    dl /= std::sqrt(d2);
    const double cosn = h.n.dot(dl);
    if (cosn <= 0) continue;
    const double cone = std::sqrt(std::max(0.0, -dl.z()) + 0.02);  // fixtures point down
    E += l.intensity * (cosn * cone / d2);
  }
  (void)ray_dir_w;
  return s.albedo.cwiseProduct(E) + s.emission;
}

ThermalSample shade_thermal(const LightingContext& ctx, const Hit& h, double fp) {
  const Scene& scene = *ctx.scene;
  const Primitive* pr = h.prim >= 0 ? &scene.primitives[h.prim] : nullptr;
  const Material m = pr ? pr->material : Material::kGround;
  const bool indoor = pr && pr->indoor;
  const bool vertical = h.face < 4;
  const uint64_t ts = hash_combine(ctx.seed, 0x7E47);  // thermal noise uses its own seeds
  const uint64_t ps = pr ? hash_combine(ts, pr->id) : ts;
  const double sun = (!indoor && !scene.night) ? std::max(0.0, h.n.dot(scene.sun_dir_w)) : 0.0;
  const double air = indoor ? kIndoor : (scene.night ? kAirNight : kAirDay);
  const double lt = pr && pr->low_texture ? 0.15 : 1.0;
  const double prim_offset = pr ? (pr->param - 0.5) * (indoor ? 0.6 : 2.0) * lt : 0.0;
  ThermalSample t;
  t.reflected_k = indoor ? kIndoor : (scene.night ? 238.0 : 252.0);
  t.temperature_k = air + prim_offset;
  t.emissivity = 0.93;
  switch (m) {
    case Material::kGround:
      // Grass and soil: patchy at metres, plus blade/clod-scale variation of its own (dry soil
      // versus green blades also differ in emissivity).
      t.temperature_k = air + (scene.night ? 0.5 : 3.0) + 14.0 * sun + 1.2 * fbm(ts + 1, h.p.x(), h.p.y(), 5.0, 3, fp) +
                        (scene.night ? 0.4 : 1.5) * rough(ts + 11, h.p.x(), h.p.y(), 0.4, 5, fp);
      t.emissivity = 0.95 + 0.02 * rough(ts + 21, h.p.x(), h.p.y(), 0.3, 4, fp);
      break;
    case Material::kAsphalt:
    case Material::kMarking:
      // Patches at metres; aggregate stones against binder at centimetres, whose contrast grows
      // with the solar load; worn and oily patches change the emissivity.
      t.temperature_k = air + (scene.night ? 3.0 : 5.0) + 16.0 * sun + 0.6 * fbm(ts + 2, h.p.x(), h.p.y(), 4.0, 3, fp) +
                        (scene.night ? 0.3 : 0.5 + 1.5 * sun) * rough(ts + 12, h.p.x(), h.p.y(), 0.2, 5, fp);
      t.emissivity = (m == Material::kMarking ? 0.93 : 0.96) + 0.015 * rough(ts + 22, h.p.x(), h.p.y(), 0.6, 5, fp);
      if (m == Material::kMarking) t.temperature_k -= 0.4;
      break;
    case Material::kPavement:
      t.temperature_k = air + (scene.night ? 1.5 : 3.0) + 12.0 * sun + 0.4 * fbm(ts + 3, h.p.x(), h.p.y(), 3.0, 3, fp) +
                        (scene.night ? 0.2 : 0.3 + 1.0 * sun) * rough(ts + 13, h.p.x(), h.p.y(), 0.25, 5, fp);
      t.emissivity = 0.94 + 0.015 * rough(ts + 23, h.p.x(), h.p.y(), 0.5, 4, fp);
      break;
    case Material::kBrickFacade:
    case Material::kPlasterFacade: {
      // Moisture and thermal mass at metres, surface roughness at centimetres, rain streaks (run
      // down the wall: stretched vertically) in the emissivity, and the floor slabs.
      t.temperature_k = air + prim_offset + 10.0 * sun + 0.6 * fbm(ps, h.u, h.v, 6.0, 3, fp) +
                        (scene.night ? 0.15 : 0.25 + 0.8 * sun) * rough(ps + 7, h.u, h.v, 0.3, 5, fp);
      t.emissivity = (m == Material::kBrickFacade ? 0.93 : 0.91) + 0.02 * rough(ps + 17, 4.0 * h.u, 0.5 * h.v, 1.0, 4, fp);
      if (vertical) {
        t.temperature_k += (scene.night ? 1.2 : 0.5) * slab_band(h.v, fp);
        const WindowCell w = windows(h.u, h.v, fp, ps);
        // Glass: opaque in LWIR, emissivity ~0.85, warm from the rooms behind at night.
        const double glass_t = air + (scene.night ? 3.5 : 1.0) + (hash_to_unit(w.key) - 0.5);
        t.temperature_k = w.pane * glass_t + (1 - w.pane) * t.temperature_k;
        t.emissivity = w.pane * 0.85 + (1 - w.pane) * t.emissivity;
      }
      break;
    }
    case Material::kCar: {
      const bool cabin = pr->half.z() < 0.3;
      t.temperature_k = air + 14.0 * sun + prim_offset * 0.5;
      t.emissivity = 0.9 + 0.015 * rough(ps + 5, h.u, h.v, 0.4, 4, fp);  // dirt film on the paint
      if (cabin && vertical) {
        const double glass = filtered_pulse(h.v - 0.08, 100.0, 0.36 / 100.0, fp);
        t.emissivity = glass * 0.85 + (1 - glass) * 0.9;
      }
      const bool warm = pr->param < (indoor ? 0.3 : 0.4);  // recently driven: engine and tyres warm
      if (warm && !cabin) {
        if (h.face == 0) t.temperature_k += 22.0;                                    // grille
        if (h.face == 4) t.temperature_k += 12.0 * std::clamp(h.q.x() / pr->half.x(), 0.0, 1.0);  // bonnet
        if (vertical && h.v < 0.22) t.temperature_k += 6.0;                           // tyres
      }
      break;
    }
    case Material::kMetalPole:
      // Galvanised steel mirrors the cold sky; oxidised patches emit more.
      t.emissivity = 0.35 + 0.08 * rough(ps + 5, h.u, h.v, 0.3, 4, fp);
      t.temperature_k = air + 6.0 * sun;
      break;
    case Material::kLampHead:
      t.temperature_k = scene.night ? 322.0 : air + 10.0 * sun;
      t.emissivity = 0.9;
      break;
    case Material::kTrunk:
      t.temperature_k = air + 0.5 + 3.0 * sun + (scene.night ? 0.2 : 0.6) * rough(ps + 5, 3.0 * h.u, h.v, 0.3, 4, fp);  // bark
      t.emissivity = 0.95;
      break;
    case Material::kFoliage:
      // Leaves sit near air temperature; transpiration keeps sunlit ones only slightly warmer.
      t.temperature_k = air - 0.8 + 2.5 * sun + 0.8 * fbm(ps + 9, h.p.x(), h.p.z(), 1.5, 3, fp) +
                        (scene.night ? 0.5 : 1.8) * fbm(ps + 19, h.p.y() + h.p.z(), h.p.x(), 0.25, 4, fp);  // leaves
      t.emissivity = 0.97;
      break;
    case Material::kConcreteFloor:
      t.temperature_k = air - 0.5 + lt * 0.3 * fbm(ts + 4, h.p.x(), h.p.y(), 6.0, 2, fp);
      t.emissivity = 0.94;
      break;
    case Material::kParkingLine: t.temperature_k = air - 0.55; t.emissivity = 0.92; break;
    case Material::kWall:
    case Material::kPlainWall:
      t.temperature_k = air + prim_offset + lt * 0.25 * fbm(ps, h.u, h.v, 5.0, 2, fp);
      t.emissivity = 0.92;
      break;
    case Material::kPillar: t.temperature_k = air - 0.2 + prim_offset; t.emissivity = 0.93; break;
    case Material::kCeiling: t.temperature_k = air + 1.0; t.emissivity = 0.93; break;
    case Material::kCeilingLight:
      t.temperature_k = h.face == 5 ? (pr->dark ? 306.0 : 318.0) : air + 4.0;
      t.emissivity = 0.9;
      break;
    case Material::kLightPanel: t.temperature_k = air + 3.0; t.emissivity = 0.86; break;
  }
  return t;
}

}  // namespace vti::sequences
