#include "sequences/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sequences/noise.hpp"

namespace vti::sequences {

void Primitive::finalise() {
  const double hx = type == Type::kBox ? half.x() : half.x();
  const double hy = type == Type::kBox ? half.y() : half.x();
  int k = 0;
  for (int sz : {-1, 1})
    for (int sy : {-1, 1})
      for (int sx : {-1, 1}) {
        const double lx = sx * hx, ly = sy * hy;
        const double wx = type == Type::kBox ? cos_yaw * lx - sin_yaw * ly : lx;
        const double wy = type == Type::kBox ? sin_yaw * lx + cos_yaw * ly : ly;
        corners[k++] = center + Vec3(wx, wy, sz * half.z());
      }
}

namespace {

// Lamp colours: the design (white-balanced) colours the scene was drawn with, and the linear sRGB
// of the lamps' spectra under a daylight (D65) white balance: a 2000 K Planckian source for
// high-pressure sodium, 4000 K for LED fixtures (M. Charity, "What color is a blackbody?",
// CIE 1931 2 deg, sRGB primaries; linearised).
const Vec3 kStreetLampDesign(1.00, 0.80, 0.55), kIndoorLampDesign(0.95, 1.0, 1.0);
const Vec3 kSodiumRgb(1.0, 0.250, 0.006), kLed4000Rgb(1.0, 0.638, 0.366);

// Channel factors that turn `design` into the colour of `spectrum` at the same luminance (Rec. 709 Y).
Vec3 lamp_tint(const Vec3& design, const Vec3& spectrum) {
  const Vec3 y(0.2126, 0.7152, 0.0722);
  const Vec3 target = spectrum * (y.dot(design) / y.dot(spectrum));
  return target.cwiseQuotient(design);
}

constexpr double kDeg = M_PI / 180.0;

// Builds primitives in the local frame of a route point: x along the route, y to the left.
class Builder {
 public:
  Builder(Scene& scene, const Route& route, uint64_t seed) : scene_(scene), route_(route), rng_(seed) {}

  struct Frame {
    Vec2 p, t, n;  // position, tangent, left normal
    double heading, kappa;
  };
  Frame frame(double s) const {
    const RoutePoint a = route_.at(s), b = route_.at(s + 0.5);
    Frame f;
    f.p = a.xy;
    f.heading = a.heading;
    f.t = Vec2(std::cos(a.heading), std::sin(a.heading));
    f.n = Vec2(-f.t.y(), f.t.x());
    f.kappa = (b.heading - a.heading) / std::max(1e-9, b.s - a.s);
    return f;
  }

  // A box centred at lateral offset `lat`, length `len` along the route, width `wid`, from z0 to z1.
  // `clearance` > 0: dropped if its footprint comes closer than that to the route (inside of turns).
  bool box(const Frame& f, double along, double lat, double len, double wid, double z0, double z1, Material m,
           double clearance, double yaw_offset = 0) {
    Primitive p;
    p.type = Primitive::Type::kBox;
    p.material = m;
    const Vec2 c = f.p + along * f.t + lat * f.n;
    p.center = Vec3(c.x(), c.y(), 0.5 * (z0 + z1));
    p.half = Vec3(0.5 * len, 0.5 * wid, 0.5 * (z1 - z0));
    p.cos_yaw = std::cos(f.heading + yaw_offset);
    p.sin_yaw = std::sin(f.heading + yaw_offset);
    return add(p, clearance);
  }
  bool cylinder(const Frame& f, double along, double lat, double r, double z0, double z1, Material m,
                double clearance) {
    Primitive p;
    p.type = Primitive::Type::kCylinder;
    p.material = m;
    const Vec2 c = f.p + along * f.t + lat * f.n;
    p.center = Vec3(c.x(), c.y(), 0.5 * (z0 + z1));
    p.half = Vec3(r, r, 0.5 * (z1 - z0));
    return add(p, clearance);
  }

  bool add(Primitive p, double clearance) {
    if (clearance > 0 && !clear(p, clearance)) return false;
    p.indoor = indoor_, p.dark = dark_, p.low_texture = low_texture_;
    p.id = static_cast<uint32_t>(scene_.primitives.size());
    if (p.param == 0) p.param = rng_.uniform();
    p.finalise();
    scene_.primitives.push_back(p);
    return true;
  }

  // Samples the footprint's outline every metre and its centre.
  bool clear(const Primitive& p, double clearance) const {
    const double hx = p.half.x(), hy = p.type == Primitive::Type::kBox ? p.half.y() : p.half.x();
    const double c = p.type == Primitive::Type::kBox ? p.cos_yaw : 1, s = p.type == Primitive::Type::kBox ? p.sin_yaw : 0;
    auto ok = [&](double lx, double ly) {
      const Vec2 w = p.center.head<2>() + Vec2(c * lx - s * ly, s * lx + c * ly);
      return route_.distance_to(w) >= clearance;
    };
    if (!ok(0, 0)) return false;
    const int nx = std::max(1, static_cast<int>(std::ceil(2 * hx))), ny = std::max(1, static_cast<int>(std::ceil(2 * hy)));
    for (int i = 0; i <= nx; ++i) {
      const double lx = -hx + 2 * hx * i / nx;
      if (!ok(lx, -hy) || !ok(lx, hy)) return false;
    }
    for (int j = 0; j <= ny; ++j) {
      const double ly = -hy + 2 * hy * j / ny;
      if (!ok(-hx, ly) || !ok(hx, ly)) return false;
    }
    return true;
  }

  void light(const Frame& f, double along, double lat, double z, const Vec3& intensity) {
    PointLight l;
    const Vec2 c = f.p + along * f.t + lat * f.n;
    l.p_w = Vec3(c.x(), c.y(), z);
    l.intensity = intensity;
    l.indoor = indoor_;
    scene_.lights.push_back(l);
  }

  void set_env(const Segment& s) {
    indoor_ = s.indoor, dark_ = s.dark, low_texture_ = s.low_texture;
  }

  // Chunk length at lateral offset `lat` so that boxes close up on the outside of turns.
  static double chunk(double step, double kappa, double lat) { return step * (1 + std::abs(kappa * lat)) + 0.3; }

  SeqRng& rng() { return rng_; }
  const Scene& scene() const { return scene_; }

 private:
  Scene& scene_;
  const Route& route_;
  SeqRng rng_;
  bool indoor_ = false, dark_ = false, low_texture_ = false;
};

// --- outdoors: a street with the platform in the right lane -------------------------------------
// Lateral layout (left positive): right pavement [-4.25,-1.75], road [-1.75, 5.25], left pavement
// [5.25, 7.75]; facades at -4.25 and 7.75.
void build_street(Builder& b, const Segment& seg, bool night, double s0, double s1, bool last, bool after_glare) {
  auto& rng = b.rng();
  const double step = 2.0;
  for (double s = s0; s < s1; s += step) {
    const auto f = b.frame(s + 0.5 * step);
    b.box(f, 0, 1.75, Builder::chunk(step, f.kappa, 3.5), 7.0, 0.0, 0.02, Material::kAsphalt, 0);
    b.box(f, 0, -3.0, Builder::chunk(step, f.kappa, 4.25), 2.5, 0.0, 0.14, Material::kPavement, 1.2);
    b.box(f, 0, 6.5, Builder::chunk(step, f.kappa, 7.75), 2.5, 0.0, 0.14, Material::kPavement, 1.2);
    // Solid edge line on the right; dashed centre line (3 m paint, 3 m gap).
    b.box(f, 0, -1.55, Builder::chunk(step, f.kappa, 1.55), 0.12, 0.0, 0.024, Material::kMarking, 0);
    if (static_cast<int>(std::floor(s / 3.0)) % 2 == 0)
      b.box(f, 0, 1.75, step + 0.02, 0.12, 0.0, 0.024, Material::kMarking, 0);
  }
  // Facades on both sides, one building after another with occasional gaps.
  for (int side : {-1, 1}) {
    double s = s0 + rng.uniform(0, 2);
    while (s < s1) {
      const double len = rng.uniform(6, 14), depth = rng.uniform(6, 10);
      // Past a stretch that drives into the low sun the street is lined with low buildings, so
      // that what stands ahead does not hide the sun.
      const double height = after_glare ? rng.uniform(2.5, 4.0) : rng.uniform(5, 16);
      const auto f = b.frame(s + 0.5 * len);
      const double facade = side < 0 ? -4.35 : 7.85;
      const Material m = rng.chance(0.5) ? Material::kBrickFacade : Material::kPlasterFacade;
      b.box(f, 0, facade + side * 0.5 * depth, len, depth, 0.0, height, m, 3.5);
      s += len + (rng.chance(0.25) ? rng.uniform(2, 6) : 0.05);
    }
  }
  // Street lamps on the right pavement; parked cars on the left edge of the road.
  for (double s = s0 + rng.uniform(2, 6); s < s1; s += 14.0) {
    const auto f = b.frame(s);
    if (b.cylinder(f, 0, -3.9, 0.08, 0.0, 5.2, Material::kMetalPole, 1.5)) {
      b.box(f, 0, -3.35, 0.35, 1.1, 5.05, 5.25, Material::kLampHead, 1.2);
      if (night) b.light(f, 0, -3.2, 4.95, kStreetLampDesign.cwiseProduct(b.scene().street_lamp_tint) * 0.16);
    }
  }
  for (double s = s0 + rng.uniform(1, 5); s < s1; s += rng.uniform(5.5, 11)) {
    const auto f = b.frame(s);
    const double lat = 4.3 + rng.uniform(-0.1, 0.1);
    if (b.box(f, 0, lat, 4.2, 1.8, 0.18, 0.95, Material::kCar, 2.2, rng.uniform(-0.05, 0.05)))
      b.box(f, -0.2, lat, 2.3, 1.6, 0.95, 1.45, Material::kCar, 2.2);
  }
  // Trees and bushes on the left pavement: vegetation-like clutter.
  for (double s = s0 + rng.uniform(0, 4); s < s1; s += rng.uniform(6, 11)) {
    const auto f = b.frame(s);
    const double lat = 6.9 + rng.uniform(-0.2, 0.2);
    if (b.cylinder(f, 0, lat, 0.14, 0.0, 2.6, Material::kTrunk, 2.0))
      b.cylinder(f, 0, lat, rng.uniform(1.0, 1.6), 2.4, rng.uniform(4.2, 5.5), Material::kFoliage, 1.8);
    if (rng.chance(0.5)) b.box(f, 2.5, 6.0, rng.uniform(0.8, 1.6), 0.8, 0.14, rng.uniform(0.7, 1.1), Material::kFoliage, 2.0);
  }
  (void)seg;
  (void)last;
}

// --- indoors: a garage (wide, pillars, parked cars) or a corridor/hall (plain) ---------------------
void build_indoor(Builder& b, const Segment& seg, double s0, double s1, bool last) {
  auto& rng = b.rng();
  const bool corridor = seg.label.find("corridor") != std::string::npos;
  const bool hall = seg.label.find("hall") != std::string::npos;
  const double half_width = corridor ? 2.6 : (hall ? 6.0 : 7.0);
  const double ceiling = corridor ? 2.8 : (hall ? 4.0 : 3.0);
  const Material wall = seg.low_texture ? Material::kPlainWall : Material::kWall;
  const double step = 2.0;
  for (double s = s0; s < s1; s += step) {
    const auto f = b.frame(s + 0.5 * step);
    b.box(f, 0, 0, Builder::chunk(step, f.kappa, half_width), 2 * half_width + 0.8, 0.0, 0.02, Material::kConcreteFloor, 0);
    b.box(f, 0, 0, Builder::chunk(step, f.kappa, half_width), 2 * half_width + 0.8, ceiling, ceiling + 0.3,
          Material::kCeiling, 0);
    for (int side : {-1, 1})
      b.box(f, 0, side * (half_width + 0.2), Builder::chunk(step, f.kappa, half_width), 0.4, 0.0, ceiling, wall,
            half_width - 0.5);
    if (!seg.low_texture && !corridor && static_cast<int>(std::floor(s / 2.5)) % 2 == 0)
      b.box(f, 0, -2.4, step, 0.1, 0.0, 0.024, Material::kParkingLine, 0);
  }
  // Ceiling fixtures: sparse and dim in a dark garage, bright (and in view: glare) otherwise;
  // farther apart in plain (low-texture) stretches, where each lamp and its halo would otherwise
  // be most of the image structure.
  const double spacing = seg.dark ? 16.0 : (seg.low_texture ? 8.0 : 5.0);
  for (double s = s0 + rng.uniform(1, 3); s < s1; s += spacing) {
    const auto f = b.frame(s);
    const double z = seg.glare ? ceiling - 0.45 : ceiling - 0.05;
    for (double lat : {0.0, corridor ? 0.0 : 3.5}) {
      if (corridor && lat != 0.0) continue;
      b.box(f, 0, lat, 1.2, 0.25, z - 0.06, z, Material::kCeilingLight, 0.3);
      const double power = seg.dark ? 0.004 : (seg.glare ? 0.05 : 0.03);
      b.light(f, 0, lat, z - 0.1, kIndoorLampDesign.cwiseProduct(b.scene().indoor_lamp_tint) * power);
    }
  }
  if (!corridor) {
    // Pillars; a plain hall has them only every other bay (its structure is the room itself).
    int bay = 0;
    for (double s = s0 + rng.uniform(0, 2); s < s1; s += 6.0, ++bay) {
      const auto f = b.frame(s);
      if (!seg.low_texture || bay % 2 == 0)
        for (int side : {-1, 1}) b.box(f, 0, side * 3.6, 0.5, 0.5, 0.0, ceiling, Material::kPillar, 2.5);
      if (!seg.low_texture)
        for (int side : {-1, 1})
          if (rng.chance(0.6))
            b.box(f, 3.0, side * 5.3, 1.8, 4.3, 0.18, 1.35, Material::kCar, 3.0, rng.uniform(-0.06, 0.06));
    }
  }
  // Indoor glare: big bright panels (windows onto daylight, light boxes) on the walls. In plain
  // stretches they are fewer and wider: large saturated areas with little edge per area.
  if (seg.glare) {
    const double panel = seg.low_texture ? 6.0 : 2.5, every = seg.low_texture ? 10.0 : 8.0;
    for (double s = s0 + 4; s < s1; s += every) {
      const auto f = b.frame(s);
      b.box(f, 0, (rng.chance(0.5) ? -1 : 1) * (half_width - 0.02), panel, 0.06, 0.6, ceiling - 0.3,
            Material::kLightPanel, half_width - 0.6);
    }
  }
  if (last) {  // an end wall closes the building beyond the lead-out
    const auto f = b.frame(s1 - 0.5);
    b.box(f, 0, 0, 0.4, 2 * half_width + 0.8, 0.0, ceiling, wall, 0);
  }
}

}  // namespace

Scene build_scene(const SequenceSpec& spec, const Route& route, uint64_t seed) {
  Scene scene;
  scene.night = spec.night;
  if (spec.effects.lamp_spectra) {
    scene.street_lamp_tint = lamp_tint(kStreetLampDesign, kSodiumRgb);
    scene.indoor_lamp_tint = lamp_tint(kIndoorLampDesign, kLed4000Rgb);
  }
  Builder b(scene, route, hash_combine(seed, 0x5CE4E));
  const int n = static_cast<int>(spec.segments.size());
  for (int i = 0; i < n; ++i) {
    const Segment& seg = spec.segments[i];
    const bool last = i == n - 1;
    const double s0 = route.segment_start(i);
    const double s1 = last ? route.total_length() : route.segment_end(i);
    b.set_env(seg);
    if (seg.indoor)
      build_indoor(b, seg, s0, s1, last);
    else
      build_street(b, seg, spec.night, s0, s1, last, i > 0 && spec.segments[i - 1].glare);
  }
  // The sun: ahead of a chosen segment (glare), else to the right-hand side of the route start.
  double azimuth = route.at(0).heading - 70 * kDeg;
  if (spec.sun_ahead_segment >= 0) {
    const int k = std::min(spec.sun_ahead_segment, n - 1);
    azimuth = route.at(0.5 * (route.segment_start(k) + route.segment_end(k))).heading;
  }
  const double el = spec.sun_elevation_deg * kDeg;
  scene.sun_dir_w = Vec3(std::cos(el) * std::cos(azimuth), std::cos(el) * std::sin(azimuth), std::sin(el));
  return scene;
}

}  // namespace vti::sequences
