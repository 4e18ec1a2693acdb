#pragma once
// The synthetic world: a bounded set of analytic primitives (yawed boxes and vertical
// cylinders) on an infinite ground plane, built along the route, plus its light sources.
// Each primitive carries a material that has both an RGB albedo/emission model and a separate
// thermal model (temperature, emissivity): see materials.hpp.
#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry/lie.hpp"
#include "sequences/route.hpp"
#include "sequences/spec.hpp"

namespace vti::sequences {

enum class Material : uint8_t {
  kGround,        // verge/dirt under everything outdoors
  kAsphalt,
  kMarking,       // road paint: visible in RGB, nearly invisible in TIR
  kPavement,
  kBrickFacade,   // bricks + windows
  kPlasterFacade, // plaster + windows
  kCar,
  kMetalPole,
  kLampHead,      // street lamp head: emissive at night
  kTrunk,
  kFoliage,
  kConcreteFloor,
  kParkingLine,
  kWall,          // indoor painted wall
  kPlainWall,     // low-texture indoor wall
  kPillar,
  kCeiling,
  kCeilingLight,  // emissive fixture
  kLightPanel,    // large bright panel (daylight window, light box): glare indoors
};

struct Primitive {
  enum class Type : uint8_t { kBox, kCylinder };
  Type type = Type::kBox;
  Material material = Material::kGround;
  bool indoor = false;
  bool dark = false;
  bool low_texture = false;
  uint32_t id = 0;          ///< seeds the primitive's texture and temperature variation
  Vec3 center = Vec3::Zero();  ///< box centre; cylinder axis point at mid-height
  Vec3 half = Vec3::Zero();    ///< box half sizes (local x along the yaw); cylinder (r, r, h/2)
  double cos_yaw = 1, sin_yaw = 0;
  double param = 0;         ///< material parameter in [0,1) (colour choice, warm engine, lit window)
  std::array<Vec3, 8> corners;  ///< world-frame bounding corners (for culling)

  Primitive() { corners.fill(Vec3::Zero()); }

  void finalise();  ///< computes corners from the shape
};

struct PointLight {
  Vec3 p_w = Vec3::Zero();
  Vec3 intensity = Vec3::Zero();  ///< RGB radiant intensity in scene units * m^2
  bool indoor = false;
};

struct Scene {
  std::vector<Primitive> primitives;
  std::vector<PointLight> lights;
  bool night = false;
  Vec3 sun_dir_w = Vec3(0, 0, 1);  ///< unit vector towards the sun
  /// Channel factors on street-lamp and indoor-fixture light (emission and illumination): their
  /// spectra seen through a daylight white balance, at unchanged luminance; ones when switched off.
  Vec3 street_lamp_tint = Vec3::Ones(), indoor_lamp_tint = Vec3::Ones();
  double ground_height = 0.0;
};

/// Builds the scene along the route for the (profile-scaled) spec. Deterministic in `seed`.
Scene build_scene(const SequenceSpec& spec, const Route& route, uint64_t seed);

}  // namespace vti::sequences
