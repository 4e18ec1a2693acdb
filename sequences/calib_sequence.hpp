#pragma once
// The CALIB sequence: the heated circle-grid board held by hand at a series of poses in front
// of the static rig (tilts up to ~50 deg, 0.5-2.5 m), seen by the four cameras through their
// sensor models (RGB noise, response, vignetting, auto-exposure; TIR optics blur, FPN, NUC,
// drift, NETD noise). Ground truth: calib/ (the true calibration) and mav0/board_gt/data.csv
// (T_c0_board per stamp). docs/calibration.md.
#include <string>

#include "core/common/log.hpp"
#include "core/io/calib_target.hpp"
#include "sequences/calib_board.hpp"
#include "sequences/generate.hpp"

namespace vti::sequences {

constexpr const char* kCalibSequenceName = "CALIB";
constexpr const char* kCalibGeneratorVersion = "vti-calib-board 1.0";

struct CalibProfile {
  std::string name = "quick";
  double image_scale = 1.0;
  int views = 60;               ///< board poses, one frame set each (the board is held still)
  double min_distance_m = 0.5;  ///< from the rig's centre to the board's centre
  double max_distance_m = 2.5;
  double max_tilt_deg = 50.0;   ///< board normal against the line of sight; 0: all fronto-parallel
  double max_roll_deg = 25.0;   ///< in-plane rotation
  double max_offset_deg = 9.0;  ///< direction of the board centre off the rig's forward axis
  double near_aim_m = 1.2;      ///< nearer views are aimed at one camera (drawn at random), not the TIR pair
  int samples = 4;              ///< samples per pixel side when rendering the board
  double nuc_at_view = 0.5;     ///< a NUC after this share of the views (FPN offsets re-drawn)
};

/// "smoke" (320x256, 24 views, 0.5-1.6 m), "quick" (640x512, 60 views), "full" (640x512, 120
/// views); throws vti::Error otherwise.
CalibProfile calib_profile(const std::string& name);

/// Writes <out_root>/CALIB. The same seed gives the same bytes.
GenerateResult generate_calib(const CalibProfile& profile, const std::string& out_root, uint64_t seed, Logger& log,
                              bool quiet = false, const io::CircleGridTarget& target = {},
                              const BoardAppearance& look = {});

}  // namespace vti::sequences
