#pragma once
// The Matcher interface: a synchronised RGB/TIR keyframe pair plus the rig calibration in,
// correspondences with scores out. The built-in CPU matcher and any later deep matcher
// (MINIMA/XoFTR behind TorchScript) implement it; callers pick one by name from a registry.
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/matching/stereo_rectifier.hpp"
#include "core/matching/types.hpp"

namespace vti::matching {

/// The calibrated pair a matcher works on. Built once per rig (rectification maps are cached).
struct PairGeometry {
  PairGeometry() = default;
  PairGeometry(const CameraCalibration& rgb, const CameraCalibration& tir, const RectifyOptions& rectify = {})
      : rectifier(rgb, tir, rectify) {}
  StereoRectifier rectifier;  ///< left = cam0 (RGB), right = cam3 (TIR)
  double min_depth_m = 0.5;   ///< search range, from the configured depth range
  double max_depth_m = 80.0;
};

class Matcher {
 public:
  virtual ~Matcher() = default;
  virtual std::string name() const = 0;
  /// Must be safe to call from one worker thread while other threads use other objects. Matches
  /// are in raw pixels of each camera.
  virtual MatchSet match(const MatchRequest& request, const PairGeometry& geometry) = 0;
};

/// Name -> factory. The factory receives the matcher's own JSON options (may be empty).
/// An object, not a global: whoever owns the estimator owns its registry.
class MatcherRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Matcher>(const nlohmann::json& options)>;
  /// Throws vti::Error if the name is taken.
  void add(const std::string& name, Factory factory);
  bool has(const std::string& name) const { return factories_.count(name) > 0; }
  std::vector<std::string> names() const;
  /// Throws vti::Error naming the unknown matcher and the known ones.
  std::unique_ptr<Matcher> create(const std::string& name, const nlohmann::json& options = nlohmann::json::object()) const;

 private:
  std::map<std::string, Factory> factories_;
};

/// A registry holding the built-in matchers ("cpu-ngf2").
MatcherRegistry builtin_matchers();

}  // namespace vti::matching
