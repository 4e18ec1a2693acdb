#pragma once
// A synthetic frame pair with exact poses and depth, for testing the landscape without a
// generated sequence: a textured, slightly slanted wall 5 m ahead of a forward-looking rig,
// seen by an RGB camera and a TIR camera 0.3 m to its right, with different textures per
// modality (the cross-spectral case) and sensor noise at realistic levels.
#include <cstdint>

#include "eval/landscape/landscape.hpp"

namespace vti::landscape {

struct SyntheticPairOptions {
  int width = 320, height = 256;
  double focal = 260.0;
  double wall_distance = 5.0;       ///< m along the body x axis
  double rgb_noise = 1.0;           ///< 8-bit grey levels
  double tir_noise_counts = 8.0;    ///< 14-bit counts
  double tir_mean_counts = 7500.0;
  double tir_contrast_counts = 400.0;
  Vec3 target_translation{0.15, 0.05, 0.02};  ///< target body position (host at the origin)
  double target_yaw_deg = 1.5;
  bool tir_noise_only = false;      ///< replace both TIR images by a flat frame + sensor noise
  uint32_t seed = 1;
};

PairInput make_synthetic_pair(const SyntheticPairOptions& options);

}  // namespace vti::landscape
