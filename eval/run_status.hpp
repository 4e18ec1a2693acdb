#pragma once
// The run folder's status.json (schema in ARCHITECTURE.md), validated. TF (tracking failure) and
// IF (initialisation failure) runs carry no metrics: tables print the status, never a number.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/common/run_status.hpp"

namespace vti::eval {

struct StatusRecord {
  RunStatus status = RunStatus::kNotAvailable;
  bool initialised = false;
  std::optional<double> init_time_s;
  bool tracking_lost = false;
  std::optional<double> lost_time_s;
  int64_t frames_processed = 0;
  std::string sequence, config, message;
  std::string method;  ///< optional: display name (baselines), "" = use the config name
  std::string group;   ///< optional: table column group, "" = look the config up

  bool ok() const { return status == RunStatus::kOk; }
  nlohmann::json to_json() const;
};

/// Parses a status object; errors name `file` and the field.
StatusRecord parse_status_record(const nlohmann::json& j, const std::string& file);
/// Reads <path>; a missing or malformed file is a vti::Error naming it.
StatusRecord read_status_record(const std::string& path);

}  // namespace vti::eval
