#include "core/matching/matching_options.hpp"

#include "core/config/config.hpp"

namespace vti::matching {

std::unique_ptr<Matcher> make_matcher(const MatcherRegistry& registry, const MatchingOptions& options) {
  if (options.matcher.rfind("cpu-", 0) == 0) {
    nlohmann::json j = config::to_json(options.cpu);
    j.erase("descriptor");  // the registry name decides it
    return registry.create(options.matcher, j);
  }
  return registry.create(options.matcher);
}

PairGeometry make_pair_geometry(const Calibration& calib, const MatchingOptions& options) {
  PairGeometry g(calib.camera("cam0"), calib.camera("cam3"), options.rectify);
  g.min_depth_m = options.triangulation.min_depth_m;
  g.max_depth_m = options.triangulation.max_depth_m;
  return g;
}

}  // namespace vti::matching
