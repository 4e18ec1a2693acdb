#include "core/common/error.hpp"
#include "core/matching/matcher.hpp"

namespace vti::matching {

void MatcherRegistry::add(const std::string& name, Factory factory) {
  require(!has(name), "matcher '" + name + "' is registered twice", {"", 0, "matcher"});
  factories_[name] = std::move(factory);
}

std::vector<std::string> MatcherRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& kv : factories_) out.push_back(kv.first);
  return out;
}

std::unique_ptr<Matcher> MatcherRegistry::create(const std::string& name, const nlohmann::json& options) const {
  auto it = factories_.find(name);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown matcher '" + name + "' (known: " + known + ")", {"", 0, "matcher"});
  }
  return it->second(options);
}

const char* reject_reason_name(RejectReason r) {
  switch (r) {
    case RejectReason::kNone: return "prior";
    case RejectReason::kEpipolar: return "epipolar";
    case RejectReason::kNegativeDepth: return "negative_depth";
    case RejectReason::kDisparityRange: return "disparity_range";
    case RejectReason::kDepthRange: return "depth_range";
    case RejectReason::kReprojection: return "reprojection";
  }
  return "unknown";
}

}  // namespace vti::matching
