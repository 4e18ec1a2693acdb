#include "sequences/spec.hpp"

#include <cmath>

#include "core/common/error.hpp"

namespace vti::sequences {

namespace {
Segment seg(const char* label, double len, double turn, bool indoor, bool dark, bool glare, bool low_texture) {
  Segment s;
  s.label = label;
  s.length_m = len;
  s.turn_deg = turn;
  s.indoor = indoor;
  s.dark = dark;
  s.glare = glare;
  s.low_texture = low_texture;
  return s;
}

// Quick routes: 20-30 m, every factor kept (every segment is kept, only shorter).
double quick_length(const std::string& name) {
  if (name == "INOUT-TRANS") return 24.0;
  return 21.0;
}
}  // namespace

nlohmann::json Challenges::to_json() const {
  return {{"outdoor", outdoor}, {"indoor", indoor}, {"dark", dark},
          {"glare", glare},     {"fpn", fpn},       {"low_texture", low_texture}};
}

Challenges SequenceSpec::challenges() const {
  Challenges c;
  for (const auto& s : segments) {
    c.outdoor |= !s.indoor;
    c.indoor |= s.indoor;
    c.dark |= s.dark;
    c.glare |= s.glare;
    c.low_texture |= s.low_texture;
  }
  c.fpn = fpn;
  return c;
}

Effects Effects::none() {
  Effects e;
  e.switch_off("all");
  return e;
}

std::vector<std::string> Effects::names() {
  return {"rgb_motion_blur", "tir_thermal_lag", "sun_veil", "flare_ghosts", "column_smear", "mains_flicker",
          "lamp_spectra"};
}

void Effects::switch_off(const std::string& list) {
  bool* flags[] = {&rgb_motion_blur, &tir_thermal_lag, &sun_veil, &flare_ghosts, &column_smear, &mains_flicker,
                   &lamp_spectra};
  const std::vector<std::string> all = names();
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, end - start);
    start = end + 1;
    if (name.empty()) continue;
    bool found = false;
    for (size_t i = 0; i < all.size(); ++i)
      if (name == all[i] || name == "all") *flags[i] = false, found = true;
    require(found, "unknown effect '" + name + "' (all, rgb_motion_blur, tir_thermal_lag, sun_veil, flare_ghosts, "
                   "column_smear, mains_flicker, lamp_spectra)", {"", 0, "effects"});
  }
}

nlohmann::json Effects::to_json() const {
  return {{"rgb_motion_blur", rgb_motion_blur}, {"tir_thermal_lag", tir_thermal_lag}, {"sun_veil", sun_veil},
          {"flare_ghosts", flare_ghosts},       {"column_smear", column_smear},       {"mains_flicker", mains_flicker},
          {"lamp_spectra", lamp_spectra},       {"mains_hz", mains_hz}};
}

std::vector<std::string> sequence_names() {
  return {"DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"};
}

std::string platform_name(Platform p) { return p == Platform::kWheeled ? "wheeled" : "quadruped"; }

SequenceSpec sequence_spec(const std::string& name) {
  SequenceSpec s;
  s.name = name;
  //                      label      length turn  indoor dark  glare  lowtex
  if (name == "DAY-OUT") {
    s.table_length_m = 104;
    s.platform = Platform::kWheeled;
    s.speed_mps = 1.0;
    s.sun_elevation_deg = 45;
    s.segments = {seg("street", 30, 0, false, false, false, false), seg("street", 22, 90, false, false, false, false),
                  seg("street", 30, 0, false, false, false, false), seg("street", 22, -60, false, false, false, false)};
  } else if (name == "NIGHT-OUT") {
    s.table_length_m = 58;
    s.platform = Platform::kQuadruped;
    s.speed_mps = 0.9;
    s.night = true;
    s.fpn = true;
    s.segments = {seg("night-street", 24, 45, false, true, false, false),
                  seg("night-street", 14, -45, false, true, false, false),
                  seg("dark-garage", 20, 0, true, true, false, false)};
  } else if (name == "GLARE-OUT") {
    s.table_length_m = 67;
    s.platform = Platform::kWheeled;
    s.speed_mps = 1.0;
    s.sun_elevation_deg = 16;
    s.sun_ahead_segment = 1;
    s.segments = {seg("street", 20, 90, false, false, false, false),
                  seg("street-into-sun", 27, 0, false, false, true, false),
                  seg("street", 20, -90, false, false, false, false)};
  } else if (name == "TIR-NOISE-IN") {
    s.table_length_m = 64;
    s.platform = Platform::kQuadruped;
    s.speed_mps = 0.9;
    s.fpn = true;
    s.segments = {seg("corridor", 20, 90, true, false, false, false),
                  seg("plain-corridor-lamps", 24, 0, true, false, true, true),
                  seg("plain-hall-lamps", 20, -90, true, false, true, true)};
  } else if (name == "INOUT-TRANS") {
    s.table_length_m = 227;
    s.platform = Platform::kWheeled;
    s.speed_mps = 1.0;
    s.sun_elevation_deg = 16;
    s.sun_ahead_segment = 2;
    s.segments = {seg("dark-garage", 60, 90, true, true, false, false),
                  seg("dark-garage-to-exit", 40, 0, true, true, false, false),
                  seg("exit-into-sun", 40, 0, false, false, true, false),
                  seg("street", 87, -90, false, false, false, false)};
  } else {
    throw Error("unknown sequence '" + name + "' (DAY-OUT, NIGHT-OUT, GLARE-OUT, TIR-NOISE-IN, INOUT-TRANS)",
                {"", 0, "sequence"});
  }
  return s;
}

Profile profile_by_name(const std::string& name, const std::string& sequence) {
  Profile p;
  p.name = name;
  if (name == "full") {
    p.target_length_m = 0;
    p.nuc_period_s = 60.0;
  } else if (name == "quick") {
    p.target_length_m = quick_length(sequence);
    p.turn_scale = 1.0;
    p.static_s = 0.6;  // enough standstill for a static IMU initialisation, without idle frames
    p.ramp_s = 1.5;
    p.nuc_period_s = 20.0;
  } else if (name == "smoke") {
    p.image_scale = 0.5;
    p.target_length_m = 3.5;
    p.turn_scale = 0.3;
    p.static_s = 0.5;
    p.ramp_s = 1.0;
    p.depth_every = 1;
    p.nuc_startup_s = {0.8, 3.0};
    p.nuc_period_s = 1e9;
    p.nuc_in_fast_turn = false;
    p.contact_sheet_times = 4;
  } else {
    throw Error("unknown profile '" + name + "' (smoke, quick, full)", {"", 0, "profile"});
  }
  return p;
}

SequenceSpec scaled_spec(const SequenceSpec& spec, const Profile& profile) {
  SequenceSpec out = spec;
  double total = 0;
  for (const auto& s : spec.segments) total += s.length_m;
  const double scale = profile.target_length_m > 0 ? profile.target_length_m / total
                                                   : spec.table_length_m / total;
  for (auto& s : out.segments) {
    s.length_m *= scale;
    s.turn_deg *= profile.turn_scale;
  }
  return out;
}

}  // namespace vti::sequences
