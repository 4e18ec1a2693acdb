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

}  // namespace vti::matching
