#pragma once
// A small CALIB sequence for the calibration tests (320x256, a few views, 2x2 samples per pixel).
#include <string>

#include "core/common/log.hpp"
#include "sequences/calib_sequence.hpp"
#include "tests/support/test_support.hpp"

namespace vti::calib::test {

inline sequences::CalibProfile tiny_profile(int views = 16) {
  sequences::CalibProfile p = sequences::calib_profile("smoke");
  p.views = views;
  p.samples = 2;
  p.min_distance_m = 1.0;
  p.max_distance_m = 1.7;
  p.near_aim_m = 0;  // every view aimed between the TIR cameras: all four see most views
  return p;
}

/// Generates into a fresh temp folder; returns the sequence folder.
inline std::string make_calib_sequence(const std::string& name, const sequences::CalibProfile& p, uint64_t seed = 1) {
  Logger& log = Logger::silent();
  return sequences::generate_calib(p, vti::test::temp_dir(name), seed, log, true).path;
}

}  // namespace vti::calib::test
