#pragma once
// Which table column group a configuration belongs to, and its column label. A small table in
// code that baselines extend by name; a run's status.json may override both ("group", "method").
#include <string>
#include <vector>

namespace vti::eval {

struct ConfigEntry {
  std::string config;  ///< the run folder's config name, e.g. "stereo-rgb"
  std::string group;   ///< "Mono RGB" | "Stereo RGB" | "Stereo TIR" | "Cross-spectral" | ...
  std::string label;   ///< column header
  bool main_table = true;  ///< false for ablation variants: they have a table of their own
  bool always = false;     ///< a column of the paper's layout even when it has no run ("not run")
};

class GroupRegistry {
 public:
  /// The paper's groups, in the paper's order: the baselines (config "<system>-<setup>", as
  /// `vti bench --baselines` names them) beside the project's own configurations.
  static GroupRegistry defaults();

  /// Adds or replaces an entry (baselines call this with their configs).
  void add(const ConfigEntry& entry);
  /// Registers a group name (before "Other") if it is new; runs may name groups of their own.
  void add_group(const std::string& group);
  /// The entry for a config; unknown configs land in "Other" with the config name as label.
  ConfigEntry lookup(const std::string& config) const;
  /// Position of a group in the table (unknown groups after the known ones, "Other" last).
  int group_rank(const std::string& group) const;
  /// Position of a config within the registry (unknown: after all known).
  int config_rank(const std::string& config) const;
  const std::vector<std::string>& groups() const { return groups_; }
  const std::vector<ConfigEntry>& entries() const { return entries_; }

 private:
  std::vector<std::string> groups_;
  std::vector<ConfigEntry> entries_;
};

/// The SRW ablation table's columns (all four, run or not), in order, with their labels.
std::vector<ConfigEntry> ablation_entries();

/// The paper's sequence order; others sort after these, alphabetically.
int sequence_rank(const std::string& sequence);
/// The ablation table's order: Table V's DAY-OUT and GLARE-OUT first, then the paper's order.
int ablation_sequence_rank(const std::string& sequence);

}  // namespace vti::eval
