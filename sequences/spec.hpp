#pragma once
// The five sequences of Table I as data: route segments with their environment, the global
// lighting, the platform, and the profiles (smoke, quick, full) that scale them.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vti::sequences {

enum class Platform { kWheeled, kQuadruped };

/// One stretch of the route. The heading changes by turn_deg along an arc at its end.
struct Segment {
  std::string label;        ///< what the stretch is ("street", "garage", ...)
  double length_m = 10;     ///< at the full profile
  double turn_deg = 0;      ///< signed heading change (left positive) over the closing arc
  bool indoor = false;
  bool dark = false;        ///< night outdoors, or an unlit garage indoors
  bool glare = false;       ///< sun ahead (outdoor) or bright lamps in view (indoor)
  bool low_texture = false; ///< plain walls and floor
};

/// Challenge factors as in Table I.
struct Challenges {
  bool outdoor = false, indoor = false, dark = false, glare = false, fpn = false, low_texture = false;
  nlohmann::json to_json() const;
};

/// Sensor and optics effects on top of the base camera models (docs/sequences.md gives the physics
/// and the source of each constant). Each can be switched off, for tests and ablations.
struct Effects {
  bool rgb_motion_blur = true;  ///< RGB integrates over its exposure along the true trajectory
  bool tir_thermal_lag = true;  ///< TIR: the microbolometer's exponential response (time constant)
  bool sun_veil = true;         ///< wide-angle lens scatter of the sun, in view or just outside it
  bool flare_ghosts = true;     ///< lens-flare ghosts of bright sources, mirrored through the centre
  bool column_smear = true;     ///< vertical smear columns through very bright regions
  bool mains_flicker = true;    ///< artificial light modulated at twice the mains frequency
  bool lamp_spectra = true;     ///< sodium street lamps and 4000 K LED fixtures, daylight white balance
  double mains_hz = 50.0;
  /// Every effect off: the base camera models only.
  static Effects none();
  /// Switches off the comma-separated effects named as in names(); throws vti::Error on others.
  void switch_off(const std::string& comma_separated);
  static std::vector<std::string> names();
  nlohmann::json to_json() const;
};

struct SequenceSpec {
  std::string name;
  double table_length_m = 0;  ///< Table I length (the full profile's target)
  Platform platform = Platform::kWheeled;
  double speed_mps = 1.0;
  bool night = false;         ///< global time of day for the sky and outdoor lighting
  double sun_elevation_deg = 40;
  /// Segment whose heading the sun faces (glare); -1: the sun stands to the side of the route.
  int sun_ahead_segment = -1;
  bool fpn = false;           ///< strong fixed-pattern noise and fast offset drift in the TIR cameras
  std::vector<Segment> segments;
  Effects effects;
  Challenges challenges() const;
};

/// Resolution, length and rendering cost of a generated version of the sequences.
struct Profile {
  std::string name = "quick";
  double image_scale = 1.0;      ///< 1 = 640x512 for every camera; 0.5 = 320x256
  double target_length_m = 0;    ///< 0 = the Table I length; else routes are scaled to this
  double turn_scale = 1.0;       ///< heading changes are multiplied by this (short routes turn less)
  double static_s = 1.0;         ///< standstill at the start (IMU initialisation)
  double ramp_s = 2.0;           ///< smooth acceleration to cruise speed
  double max_duration_s = 0;     ///< 0 = until the route ends; else the sequence is cut here
  int depth_every = 5;           ///< write depth for cam0/cam2 every n-th frame
  bool supersample = true;       ///< adaptive 2x2 supersampling of RGB edges
  std::vector<double> nuc_startup_s{0.8, 4.5};  ///< the two forced NUCs after power-up
  double nuc_period_s = 20.0;    ///< automatic NUCs after the startup ones
  bool nuc_in_fast_turn = true;  ///< schedule one NUC where the yaw rate peaks
  int contact_sheet_times = 6;
};

/// "DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"; throws vti::Error otherwise.
SequenceSpec sequence_spec(const std::string& name);
std::vector<std::string> sequence_names();

/// "smoke", "quick", "full"; the quick target lengths live in the spec table (20-30 m each).
Profile profile_by_name(const std::string& name, const std::string& sequence);

/// The spec with lengths and turns scaled for the profile.
SequenceSpec scaled_spec(const SequenceSpec& spec, const Profile& profile);

std::string platform_name(Platform p);

}  // namespace vti::sequences
