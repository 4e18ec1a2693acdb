// The registry of built-in matchers. A deep matcher (MINIMA/XoFTR) would add itself here.
#include "core/config/config.hpp"
#include "core/matching/cpu_matcher.hpp"

namespace vti::matching {

MatcherRegistry builtin_matchers() {
  MatcherRegistry reg;
  reg.add("cpu-ngf2", [](const nlohmann::json& j) {
    CpuMatcherOptions o;
    if (!j.is_null() && !j.empty()) config::apply_json(o, j, "<matcher options>");
    return std::make_unique<CpuMatcher>(o);
  });
  return reg;
}

}  // namespace vti::matching
