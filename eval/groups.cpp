#include "eval/groups.hpp"

#include <algorithm>

namespace vti::eval {

GroupRegistry GroupRegistry::defaults() {
  GroupRegistry r;
  r.groups_ = {"Mono RGB", "Stereo RGB", "Stereo TIR", "Cross-spectral", "Other"};
  r.add({"dmvio-mono-rgb", "Mono RGB", "DM-VIO"});
  r.add({"mono-rgb", "Mono RGB", "Ours (mono RGB)", true, true});
  for (const char* setup : {"stereo-rgb", "stereo-tir"}) {
    const std::string group = std::string(setup) == "stereo-rgb" ? "Stereo RGB" : "Stereo TIR";
    r.add({std::string("vins-fusion-") + setup, group, "VINS-Fusion"});
    r.add({std::string("orbslam3-") + setup, group, "ORB-SLAM3"});
    r.add({std::string("okvis2-") + setup, group, "OKVIS2"});
    r.add({std::string("openvins-") + setup, group, "OpenVINS"});
    r.add({setup, group, std::string("Ours (") + (group == "Stereo RGB" ? "stereo RGB" : "stereo TIR") + ")", true, true});
  }
  r.add({"rovtio-rgb-tir", "Cross-spectral", "ROVTIO"});
  r.add({"cross", "Cross-spectral", "Ours", true, true});
  r.add({"cross-no-srw", "Cross-spectral", "Ours w/o SRW", false});
  r.add({"cross-no-priors", "Cross-spectral", "Ours w/o priors", false});
  r.add({"cross-rgb-only", "Mono RGB", "Ours (RGB only)", false});
  return r;
}

void GroupRegistry::add_group(const std::string& group) {
  if (std::find(groups_.begin(), groups_.end(), group) != groups_.end()) return;
  groups_.insert(std::find(groups_.begin(), groups_.end(), "Other"), group);  // new groups before "Other"
}

void GroupRegistry::add(const ConfigEntry& entry) {
  add_group(entry.group);
  for (auto& e : entries_)
    if (e.config == entry.config) {
      e = entry;
      return;
    }
  entries_.push_back(entry);
}

ConfigEntry GroupRegistry::lookup(const std::string& config) const {
  for (const auto& e : entries_)
    if (e.config == config) return e;
  return {config, "Other", config};
}

int GroupRegistry::group_rank(const std::string& group) const {
  auto it = std::find(groups_.begin(), groups_.end(), group);
  if (it == groups_.end()) return static_cast<int>(groups_.size());
  return static_cast<int>(it - groups_.begin());
}

int GroupRegistry::config_rank(const std::string& config) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].config == config) return static_cast<int>(i);
  return static_cast<int>(entries_.size());
}

std::vector<ConfigEntry> ablation_entries() {
  return {{"cross", "SRW ablation", "Full"},
          {"cross-no-srw", "SRW ablation", "w/o SRW"},
          {"cross-no-priors", "SRW ablation", "w/o priors"},
          {"cross-rgb-only", "SRW ablation", "RGB only"}};
}

int ablation_sequence_rank(const std::string& sequence) {
  if (sequence == "DAY-OUT") return 0;
  if (sequence == "GLARE-OUT") return 1;
  return 2 + sequence_rank(sequence);
}

int sequence_rank(const std::string& sequence) {
  static const char* kOrder[] = {"DAY-OUT", "NIGHT-OUT", "GLARE-OUT", "TIR-NOISE-IN", "INOUT-TRANS"};
  for (int i = 0; i < 5; ++i)
    if (sequence == kOrder[i]) return i;
  return 5;
}

}  // namespace vti::eval
