#pragma once
// The generator's own scene, rebuilt from sequence.json (name, profile, seed), as the truth of
// what a TIR pixel sees: the surface's kinetic temperature and the apparent temperature the
// camera's radiometry makes of emission plus reflection. Only for sequences of this generator.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/common/time.hpp"
#include "core/geometry/camera.hpp"
#include "core/geometry/lie.hpp"

namespace vti::map {

struct SurfaceSample {
  double depth = 0;          ///< ray parameter: camera Z-depth of the hit (0: sky)
  double temperature_k = 0;  ///< the surface's temperature (the sky's apparent one)
  double signal = 0;         ///< the renderer's radiometric signal: emission + reflection [counts - O]
  double apparent_k = 0;     ///< blackbody-equivalent temperature of that signal
};

class SurfaceTruth {
 public:
  /// Null when sequence.json names no generator sequence.
  static std::unique_ptr<SurfaceTruth> open(const nlohmann::json& info);
  ~SurfaceTruth();
  /// Ray from the camera centre o_w along d_w = R_w_c (x, y, 1); focal [px] sets the footprint.
  /// `platform_w` chooses the lights (the generator lights each frame from the platform's position).
  /// What one raw TIR pixel records: the signal of the rays through the pixels around it, weighted
  /// by the generator's optics blur (a Gaussian of optics_blur_px, cut at 3 sigma), as apparent
  /// temperature; the centre ray's surface in `centre`.
  double pixel_apparent_k(const CameraModel& cam, const SE3& T_w_c, const Vec2& raw_pixel, const Vec3& platform_w,
                          SurfaceSample* centre) const;
  double optics_blur_px() const;

  SurfaceSample sample(const Vec3& o_w, const Vec3& d_w, double focal, const Vec3& platform_w) const;

 private:
  struct Impl;
  explicit SurfaceTruth(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vti::map
