#pragma once
// The run folder's status.json (schema in ARCHITECTURE.md), validated. TF (tracking failure) and
// IF (initialisation failure) runs carry no metrics: tables print the status, never a number.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace vti::eval {

struct RunStatus {
  std::string status = "n/a";  ///< "ok" | "TF" | "IF" | "crashed" | "timeout" | "n/a"
  bool initialised = false;
  std::optional<double> init_time_s;
  bool tracking_lost = false;
  std::optional<double> lost_time_s;
  int64_t frames_processed = 0;
  std::string sequence, config, message;
  std::string method;  ///< optional: display name (baselines), "" = use the config name
  std::string group;   ///< optional: table column group, "" = look the config up

  bool ok() const { return status == "ok"; }
  nlohmann::json to_json() const;
};

/// True for the six status words of the schema.
bool is_known_status(const std::string& status);

/// Parses a status object; errors name `file` and the field.
RunStatus parse_run_status(const nlohmann::json& j, const std::string& file);
/// Reads <path>; a missing or malformed file is a vti::Error naming it.
RunStatus read_run_status(const std::string& path);

}  // namespace vti::eval
