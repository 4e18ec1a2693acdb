#pragma once
// Adapters chosen by name. Adding a system = one folder with its adapter file and README, and
// one line in registry.cpp.
#include <memory>
#include <string>
#include <vector>

#include "baselines_adapters/baseline.hpp"

namespace vti::baselines {

/// The adapter registered as `name`; a vti::Error lists the known names otherwise.
const Adapter& find_adapter(const std::string& name);
/// Registry keys in table order: okvis2, openvins, orbslam3, vins-fusion, dmvio, rovtio.
std::vector<std::string> adapter_names();

// Factories, one per adapter folder.
std::unique_ptr<Adapter> make_okvis2_adapter();
std::unique_ptr<Adapter> make_openvins_adapter();
std::unique_ptr<Adapter> make_orbslam3_adapter();
std::unique_ptr<Adapter> make_vins_fusion_adapter();
std::unique_ptr<Adapter> make_dmvio_adapter();
std::unique_ptr<Adapter> make_rovtio_adapter();

}  // namespace vti::baselines
