#pragma once
// The points a run's sliding window leaves behind (ARCHITECTURE.md, run folder `points.ply`):
// each point as its host keyframe's window last held it, with the host pixel's raw value.
// Binary little-endian PLY with named properties, so that common viewers show x y z and colour.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/time.hpp"
#include "core/geometry/calibration.hpp"

namespace vti::io {

struct MapPointRecord {
  Vec3 p_w = Vec3::Zero();  ///< world position at the host's final estimate
  Timestamp t_ns = 0;       ///< host keyframe stamp (stored as seconds: exact to ~0.1 us)
  int keyframe = 0;         ///< host keyframe id (order of insertion into the window)
  int camera = 0;           ///< host camera number in the calibration (cam2 -> 2)
  Modality modality = Modality::kRgb;
  std::array<uint8_t, 3> rgb{};  ///< RGB host: the raw pixel (grey when the run read grey); TIR: 0
  uint16_t counts = 0;           ///< TIR host: raw counts at the host pixel; RGB: 0
  Vec2 uv = Vec2::Zero();        ///< host pixel in the undistorted pinhole image
  Vec2 uv_raw = Vec2::Zero();    ///< the same pixel in the raw (distorted) image
  double inv_depth = 0;          ///< 1/z in the host camera
  /// 1 / H_rho_rho of the last window Hessian holding the point (its conditional variance given
  /// the keyframe states, for unit photometric noise); NaN when no Hessian held it.
  double inv_depth_var = 0;
  bool stereo = false;  ///< depth initialised from the static stereo pair
};

/// Throws vti::Error naming the file when it cannot be written.
void write_map_points_ply(const std::string& path, const std::vector<MapPointRecord>& points);
/// Reads what write_map_points_ply wrote; anything else (another header, a short body) is an
/// error naming the file and the header line or property.
std::vector<MapPointRecord> read_map_points_ply(const std::string& path);

}  // namespace vti::io
