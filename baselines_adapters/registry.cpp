#include "baselines_adapters/registry.hpp"

#include "core/common/error.hpp"

namespace vti::baselines {

namespace {
// Built once, never mutated afterwards: lookups are safe from several harness threads.
const std::vector<std::unique_ptr<Adapter>>& registry() {
  static const std::vector<std::unique_ptr<Adapter>> all = [] {
    std::vector<std::unique_ptr<Adapter>> v;
    v.push_back(make_okvis2_adapter());
    v.push_back(make_openvins_adapter());
    v.push_back(make_orbslam3_adapter());
    v.push_back(make_vins_fusion_adapter());
    v.push_back(make_dmvio_adapter());
    v.push_back(make_rovtio_adapter());
    return v;
  }();
  return all;
}
}  // namespace

const Adapter& find_adapter(const std::string& name) {
  for (const auto& a : registry())
    if (a->name() == name) return *a;
  std::string known;
  for (const auto& a : registry()) known += (known.empty() ? "" : ", ") + a->name();
  throw Error("unknown baseline '" + name + "' (known: " + known + ")", {"", 0, "name"});
}

std::vector<std::string> adapter_names() {
  std::vector<std::string> out;
  for (const auto& a : registry()) out.push_back(a->name());
  return out;
}

}  // namespace vti::baselines
