#include "core/matching/matching_options.hpp"

#include "core/common/error.hpp"
#include "core/config/config.hpp"

namespace vti::matching {

std::unique_ptr<Matcher> make_matcher(const MatcherRegistry& registry, const MatchingOptions& options) {
  if (options.matcher.rfind("cpu-", 0) == 0) {
    return registry.create(options.matcher, config::to_json(options.cpu));
  }
  return registry.create(options.matcher);
}

PairGeometry make_pair_geometry(const Calibration& calib, const MatchingOptions& options,
                                const std::string& rgb_camera) {
  auto require_camera = [&](const std::string& label, const char* field) {
    require(calib.has_camera(label), "the calibration has no camera '" + label + "'", {"", 0, field});
  };
  require_camera(rgb_camera, "cam0");  // the RGB host camera
  require_camera(options.tir_camera, "tir_camera");
  PairGeometry g(calib.camera(rgb_camera), calib.camera(options.tir_camera), options.rectify);
  g.min_depth_m = options.triangulation.min_depth_m;
  g.max_depth_m = options.triangulation.max_depth_m;
  return g;
}

}  // namespace vti::matching
