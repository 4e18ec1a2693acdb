#pragma once
// The generator's own scene, rebuilt from sequence.json (name, profile, seed), as the truth of
// what a TIR pixel sees: the surface's kinetic temperature and the apparent temperature the
// camera's radiometry makes of emission plus reflection. Only for sequences of this generator.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/time.hpp"
#include "core/geometry/lie.hpp"

namespace vti::map {

struct SurfaceSample {
  double depth = 0;          ///< ray parameter: camera Z-depth of the hit (0: sky)
  double temperature_k = 0;  ///< the surface's temperature
  double apparent_k = 0;     ///< blackbody-equivalent temperature of emission + reflection
};

class SurfaceTruth {
 public:
  /// Null when sequence.json names no generator sequence (or another generator version's).
  static std::unique_ptr<SurfaceTruth> open(const nlohmann::json& info);
  ~SurfaceTruth();
  /// Ray from the camera centre o_w along d_w = R_w_c (x, y, 1); focal [px] sets the footprint.
  /// `platform_w` chooses the lights (the generator lights each frame from the platform's position).
  std::optional<SurfaceSample> sample(const Vec3& o_w, const Vec3& d_w, double focal, const Vec3& platform_w) const;

 private:
  struct Impl;
  explicit SurfaceTruth(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vti::map
