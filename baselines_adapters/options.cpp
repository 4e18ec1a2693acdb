#include "baselines_adapters/options.hpp"

#include "core/common/error.hpp"

namespace vti::baselines {

SystemOptions& BaselinesOptions::system(const std::string& name) {
  if (name == "okvis2") return systems.okvis2;
  if (name == "openvins") return systems.openvins;
  if (name == "orbslam3") return systems.orbslam3;
  if (name == "vins-fusion") return systems.vins_fusion;
  if (name == "dmvio") return systems.dmvio;
  if (name == "rovtio") return systems.rovtio;
  throw Error("no options for baseline '" + name + "'", {"", 0, name});
}

const SystemOptions& BaselinesOptions::system(const std::string& name) const {
  return const_cast<BaselinesOptions*>(this)->system(name);
}

}  // namespace vti::baselines
